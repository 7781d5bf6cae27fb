// smac_fit_sensor: fits a spinning LiDAR from unlabelled real scans in laser order and
// writes a sensor file that the simulator and the projection read (docs/simulator.md,
// "Fitted sensor"). Per laser: the elevation cone, the origin height and tilt terms, the
// firings per revolution (core/range/laser_fit.h), and the share of returns lost, calibrated
// against simulated scans of the fitted geometry. With labelled frames, also the per-class
// remission transfer that maps the simulator's remission distribution onto the real one, and
// with --remission-by-range the remission's fall-off with range. Always the lasers' relative
// remission gains; with --parity the alternation of consecutive firings, with --drop-runs the
// lost returns drawn in runs of the measured length, with --range-noise the range noise.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>

#include <boost/program_options.hpp>

#include "common/parse_options.h"
#include "common/progress_bar.h"
#include "common/scene_option.h"
#include "common/tool_main.h"
#include "pcl_smac/core/io/dataset.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/range/laser_fit.h"
#include "pcl_smac/core/range/laser_runs.h"
#include "pcl_smac/core/range/sensor.h"
#include "pcl_smac/sim/random.h"
#include "pcl_smac/sim/simulator.h"

namespace po = boost::program_options;
using namespace pcl_smac;

namespace {

constexpr int kQuantiles = 101;
constexpr std::size_t kMinClassPoints = 2000;
constexpr int kSectors = 32;  // azimuth sectors of the per-laser drop (11.25 deg each)

// Remission values by raw semantic id. The transfer is per raw id, not per train class: a
// train class pools raw ids of different remission (road holds lane markings), and the
// simulator's mix of them differs from the real one.
using ClassValues = std::map<int, std::vector<double>>;

// The transfer is fitted on the returns inside this range, where the real remission does not
// yet depend on range; the remission by range is fitted after it, on all returns.
constexpr double kTransferRange = 25.0;
constexpr double kRangeBin = 5.0;  // metres per remission-by-range bin
constexpr int kRangeBins = 16;     // to 80 m; farther returns are few

// Returns beyond `max_range` are left out.
void addRemission(const Cloud& cloud, const std::vector<std::uint32_t>& labels, const ClassConfig& classes,
                  double scale, std::uint64_t dither_seed, double max_range, ClassValues& out) {
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::uint32_t raw = labels[i] & 0xFFFFu;
    if (classes.toTrain(raw) <= 0) continue;
    if (cloud[i].getVector3fMap().norm() > max_range) continue;
    double r = cloud[i].intensity * scale;
    // The simulator rounds to KITTI's 0.01 steps; undo the rounding in distribution, so
    // that the transfer sees a continuous variable.
    if (dither_seed) r += 0.01 * (static_cast<double>(sim::mix64(dither_seed + i) & 0xFFFFu) / 65536.0 - 0.5);
    out[static_cast<int>(raw)].push_back(r);
  }
}

// Remission by range bin and raw class (labelled returns): the zero returns and the others'
// values. By class, so that a bin's fit does not mistake the two sides' different class mix
// at that range for a change of remission with range.
struct RangeRemission {
  struct Bin {
    std::size_t zeros = 0;
    std::vector<double> values;
  };
  std::map<int, std::vector<Bin>> classes;  // raw id -> bins
  void add(const Cloud& cloud, const std::vector<std::uint32_t>& labels, const ClassConfig& config, double scale) {
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const std::uint32_t raw = labels[i] & 0xFFFFu;
      if (config.toTrain(raw) <= 0) continue;
      const double r = cloud[i].getVector3fMap().norm(), v = cloud[i].intensity * scale;
      if (!std::isfinite(r) || !std::isfinite(v) || r >= kRangeBin * kRangeBins) continue;
      auto& bins = classes[static_cast<int>(raw)];
      if (bins.empty()) bins.resize(kRangeBins);
      Bin& b = bins[static_cast<std::size_t>(r / kRangeBin)];
      if (v < 0.005) ++b.zeros;
      else b.values.push_back(v);
    }
  }
};

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// One row per bin at its centre. Inside kTransferRange the transfer already matches each
// class, so the rows there are gain 1 and zero 0. Beyond it, per class with enough returns on
// both sides: the gain that brings the simulated non-zero median to the real one, and the
// share of the simulated non-zero returns that must become 0 for the real zero share; the
// bin's row is their mean weighted by the class's real returns in the bin.
std::vector<RemissionRangeRow> fitRemissionByRange(const RangeRemission& real, const RangeRemission& simulated) {
  constexpr std::size_t kMinClassBinPoints = 200;
  std::vector<RemissionRangeRow> rows;
  for (int b = 0; b < kRangeBins; ++b) {
    const double centre = (b + 0.5) * kRangeBin;
    if (centre < kTransferRange) {
      rows.push_back({centre, 1.0, 0.0});
      continue;
    }
    double weight = 0.0, gain = 0.0, zero = 0.0;
    for (const auto& [raw, real_bins] : real.classes) {
      const auto it = simulated.classes.find(raw);
      if (it == simulated.classes.end()) continue;
      const RangeRemission::Bin &rb = real_bins[b], &sb = it->second[b];
      const std::size_t nr = rb.zeros + rb.values.size(), ns = sb.zeros + sb.values.size();
      if (nr < kMinClassBinPoints || ns < kMinClassBinPoints || rb.values.empty() || sb.values.empty()) continue;
      const double zr = static_cast<double>(rb.zeros) / nr, zs = static_cast<double>(sb.zeros) / ns;
      const double w = static_cast<double>(nr);
      gain += w * median(rb.values) / median(sb.values);
      zero += w * (zs < 1.0 ? std::clamp((zr - zs) / (1.0 - zs), 0.0, 1.0) : 0.0);
      weight += w;
    }
    if (weight < kMinClassBinPoints) continue;
    rows.push_back({centre, std::round(std::clamp(gain / weight, 0.0, 10.0) * 1000.0) / 1000.0,
                    std::round(zero / weight * 1000.0) / 1000.0});
  }
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  return tools::runTool("smac_fit_sensor", [&]() {
    std::vector<std::string> scan_roots, labelled_roots;
    std::string out, base_name, name, scene_path;
    int sim_scans = 20, max_scans = 0;
    bool by_range = false, drop_runs = false, parity = false, range_noise = false;
    po::options_description opts("Usage: smac_fit_sensor --scans ROOT [--scans ROOT ...] [--labelled ROOT ...] --out FILE.yaml");
    opts.add_options()("help,h", "show this help")
        ("scans", po::value(&scan_roots)->multitoken(),
         "unlabelled or labelled scans in laser order: a SemanticKITTI root, a velodyne/ folder's parent, or a folder of .bin")
        ("labelled", po::value(&labelled_roots)->multitoken(),
         "labelled frames for the per-class remission transfer (also used for the geometry)")
        ("base", po::value(&base_name)->default_value("hdl64-spec"), "preset or YAML that gives the image size, ranges and noise")
        ("name", po::value(&name)->default_value("hdl64"), "name written into the sensor file")
        ("sim-scans", po::value(&sim_scans)->default_value(20), "simulated scans for the drop and remission calibration")
        ("max-scans", po::value(&max_scans)->default_value(0), "use at most this many real scans (0: all)")
        ("remission-by-range", po::bool_switch(&by_range),
         "also fit the remission's fall-off with range (needs --labelled): the transfer from the returns within 25 m, "
         "then a gain and a zero probability per 5 m beyond")
        ("drop-runs", po::bool_switch(&drop_runs),
         "let the simulator lose returns in runs of the mean length measured on the real lasers (drop_run_length), "
         "instead of ray by ray; the rates stay the same")
        ("parity", po::bool_switch(&parity),
         "also fit the alternation of remission between consecutive firings of a laser (remission_parity)")
        ("range-noise", po::bool_switch(&range_noise),
         "also write the range noise measured along the real lasers (range_noise_std; otherwise the --base's)")
        ("out", po::value(&out), "sensor YAML to write");
    tools::addSceneOption(opts, scene_path);
    const std::optional<po::variables_map> vm = tools::parseOptions(argc, argv, opts);
    if (!vm) return 0;
    if (out.empty()) throw tools::UsageError{"need --out FILE.yaml"};
    const sim::SceneParams scene = tools::sceneFromOption(scene_path);
    if (scan_roots.empty() && labelled_roots.empty()) throw tools::UsageError{"need --scans ROOT or --labelled ROOT"};
    if (sim_scans < 1) throw tools::UsageError{"--sim-scans must be at least 1"};
    if (by_range && labelled_roots.empty()) throw tools::UsageError{"--remission-by-range needs --labelled ROOT"};
    const double transfer_range = by_range ? kTransferRange : std::numeric_limits<double>::infinity();
    const ClassConfig classes = ClassConfig::loadDefault();
    SensorParams sensor = SensorParams::fromNameOrFile(base_name);
    sensor.name = name;
    sensor.lasers.clear();
    sensor.remission_transfer.clear();
    sensor.remission_by_range.clear();
    // The fitted per-laser and per-sector drop carry every loss the real scans show; a uniform
    // random dropout on top would lose returns the real sensor keeps (docs/simulator.md).
    sensor.dropout_rate = 0.0;

    // Real scans: every root's files; labelled roots also give per-class remission.
    std::vector<Cloud> clouds;
    std::vector<std::string> ids;
    ClassValues real_remission;
    RangeRemission real_by_range;
    std::vector<std::pair<std::string, bool>> roots;
    for (const auto& r : scan_roots) roots.push_back({r, false});
    for (const auto& r : labelled_roots) roots.push_back({r, true});
    for (const auto& [root, labelled] : roots) {
      const std::vector<ScanFile> files = listScanFiles(root);
      for (const ScanFile& f : files) {
        if (max_scans > 0 && static_cast<int>(clouds.size()) >= max_scans) break;
        tools::refuseOverwrite(f.scan, out);
        Cloud cloud;
        readCloud(f.scan, cloud);
        if (labelled) {
          if (f.labels.empty()) throw fileError(f.scan, "has no label file, but its root was given as --labelled");
          const auto labels = readLabels(f.labels, static_cast<long long>(cloud.size()));
          addRemission(cloud, labels, classes, sensor.intensity_scale, 0, transfer_range, real_remission);
          real_by_range.add(cloud, labels, classes, sensor.intensity_scale);
        }
        clouds.push_back(std::move(cloud));
        ids.push_back(root + ": " + f.id);
      }
    }
    const LaserFit fit = fitLasers(clouds, sensor.height, ids, kSectors);
    for (const auto& line : fit.skipped) std::fprintf(stderr, "smac_fit_sensor: skipped %s\n", line.c_str());
    sensor.lasers = fit.lasers;
    // The lasers' relative sensitivities (from the returns alone), before the simulated scans
    // that the remission transfer is fitted on, so that the transfer keeps them.
    const std::vector<double> gains = fitLaserRemissionGains(clouds, sensor.height);
    for (std::size_t l = 0; l < sensor.lasers.size(); ++l) sensor.lasers[l].remission_gain = std::round(gains[l] * 1000.0) / 1000.0;
    // And how consecutive firings of a laser alternate in remission.
    const double fitted_parity = std::round(fitRemissionParity(clouds, fit.lasers) * 1000.0) / 1000.0;
    sensor.remission_parity = parity ? fitted_parity : 0.0;
    // The range noise along the lasers (an upper bound: the near returns' own curvature adds to it).
    const double fitted_noise = std::round(fitRangeNoise(clouds) * 10000.0) / 10000.0;
    const double base_noise = sensor.range_noise_std;
    if (range_noise && fitted_noise > 0.0) sensor.range_noise_std = fitted_noise;
    // How the real returns go missing: the mean length of the runs of lost returns between two
    // returns of one surface, along each laser (with --drop-runs the simulator draws its drop in
    // such runs; docs/simulator.md, "Measured: lost returns in runs").
    LostReturnRuns real_runs;
    {
      std::vector<int> firings;
      for (const LaserGeometry& l : fit.lasers) firings.push_back(l.firings);
      std::nth_element(firings.begin(), firings.begin() + firings.size() / 2, firings.end());
      for (const Cloud& cloud : clouds) real_runs += lostReturnRuns(cloud, firings[firings.size() / 2]);
      sensor.drop_run_length = drop_runs ? std::max(1.0, std::round(real_runs.meanLength() * 10.0) / 10.0) : 1.0;
    }

    // Simulated scans of the fitted geometry, with no extra drop: the per-laser returns to
    // calibrate the drop against.
    sim::SimulatorParams sp;
    sp.sensor = sensor;
    sp.scene = scene;  // the scenes the drop and the transfer are fitted against
    sp.deskew = true;
    std::vector<double> sim_points(fit.lasers.size(), 0.0);
    std::vector<std::vector<double>> sim_sectors(fit.lasers.size(), std::vector<double>(kSectors, 0.0));
    int sim_used = 0;
    {
      const sim::Simulator simulator(sp);
      tools::ProgressBar bar("simulated scans", static_cast<std::size_t>(sim_scans), "scan");
      for (int k = 0; k < sim_scans; ++k) {
        const sim::SimulatedScan s = simulator.scan(static_cast<std::uint64_t>(k) + 1);
        const auto runs = splitLaserRuns(s.cloud);
        if (runs.size() == fit.lasers.size()) {
          ++sim_used;
          for (std::size_t l = 0; l < runs.size(); ++l) {
            sim_points[l] += static_cast<double>(runs[l].size());
            for (std::size_t i = runs[l].begin; i < runs[l].end; ++i) sim_sectors[l][sectorOf(s.cloud[i], kSectors)] += 1.0;
          }
        }
        bar.advance();
      }
      bar.finish();
    }
    if (sim_used == 0) throw Error("no simulated scan split into " + std::to_string(fit.lasers.size()) + " lasers");
    for (std::size_t l = 0; l < sensor.lasers.size(); ++l) {
      const double simulated = sim_points[l] / sim_used;
      sensor.lasers[l].drop_rate = simulated > 0.0 ? std::clamp(1.0 - fit.points_per_scan[l] / simulated, 0.0, 0.95) : 0.0;
      // By sector: the real returns against the simulated ones where the same laser looks
      // (the ego vehicle's body hides the lowest lasers in some directions only).
      std::vector<double>& sector = sensor.lasers[l].sector_drop;
      sector.assign(kSectors, 0.0);
      for (int k = 0; k < kSectors; ++k) {
        const double sim_k = sim_sectors[l][k] / sim_used;
        sector[k] = sim_k > 0.0 ? std::clamp(1.0 - fit.sector_points[l][k] / sim_k, 0.0, 0.98) : 0.0;
        sector[k] = std::round(sector[k] * 1000.0) / 1000.0;
      }
    }
    // Then scans of the final geometry and drop, with no transfer and no alternation (which
    // comes after the transfer): the raw remission per class that the transfer starts from
    // (the drop changes which returns remain).
    ClassValues sim_remission;
    {
      sp.sensor = sensor;
      sp.sensor.remission_parity = 0.0;
      const sim::Simulator simulator(sp);
      tools::ProgressBar bar("simulated scans (remission)", static_cast<std::size_t>(sim_scans), "scan");
      for (int k = 0; k < sim_scans; ++k) {
        const sim::SimulatedScan s = simulator.scan(static_cast<std::uint64_t>(k) + 1);
        addRemission(s.cloud, s.labels, classes, sensor.intensity_scale, 0x5EEDull + static_cast<std::uint64_t>(k) * 1000003,
                     transfer_range, sim_remission);
        bar.advance();
      }
      bar.finish();
    }
    std::vector<std::string> transferred;
    for (const auto& [raw, real_values] : real_remission) {
      const auto sim_values = sim_remission.find(raw);
      if (real_values.size() < kMinClassPoints || sim_values == sim_remission.end() ||
          sim_values->second.size() < kMinClassPoints)
        continue;
      sensor.remission_transfer[raw] = fitRemissionTransfer(sim_values->second, real_values, kQuantiles, sensor.remission_parity);
      transferred.push_back(classes.rawName(static_cast<std::uint32_t>(raw)));
    }
    // Last, scans with the transfer: the remission by range that the labelled real frames add to it.
    if (by_range) {
      sp.sensor = sensor;
      const sim::Simulator simulator(sp);
      RangeRemission sim_by_range;
      tools::ProgressBar bar("simulated scans (remission by range)", static_cast<std::size_t>(sim_scans), "scan");
      for (int k = 0; k < sim_scans; ++k) {
        const sim::SimulatedScan scan = simulator.scan(static_cast<std::uint64_t>(k) + 1);
        sim_by_range.add(scan.cloud, scan.labels, classes, sensor.intensity_scale);
        bar.advance();
      }
      bar.finish();
      sensor.remission_by_range = fitRemissionByRange(real_by_range, sim_by_range);
    }

    std::ostringstream cmd;
    for (int i = 0; i < argc; ++i) cmd << (i ? " " : "") << argv[i];
    std::string classes_line;
    for (const auto& c : transferred) classes_line += (classes_line.empty() ? "" : ", ") + c;
    writeSensorFile(out, sensor,
                    {"Sensor '" + name + "' fitted by smac_fit_sensor from " + std::to_string(fit.scans_used) +
                         " real scans (" + std::to_string(fit.skipped.size()) + " skipped) and " +
                         std::to_string(sim_used) + " simulated scans.",
                     "Command: " + cmd.str(),
                     "Remission transfer for: " + (classes_line.empty() ? std::string("none") : classes_line) +
                         (by_range ? " (fitted on the returns within " + std::to_string(static_cast<int>(kTransferRange)) +
                                         " m); remission by range from the labelled returns beyond it"
                                   : std::string())});
    std::printf("| laser | elevation deg | origin z m | sin deg | cos deg | firings | drop | remission gain | spread deg | residual deg | returns real | returns sim |\n"
                "|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (std::size_t l = 0; l < sensor.lasers.size(); ++l) {
      const LaserGeometry& g = sensor.lasers[l];
      std::printf("| %zu | %.3f | %.3f | %.3f | %.3f | %d | %.3f | %.3f | %.3f | %.3f | %.0f | %.0f |\n", l, g.elevation_deg,
                  g.origin_z, g.sin_deg, g.cos_deg, g.firings, g.drop_rate, g.remission_gain, fit.spread_deg[l], fit.residual_deg[l],
                  fit.points_per_scan[l], sim_points[l] / sim_used);
    }
    if (by_range) {
      std::printf("\n| range m | gain | zero probability |\n|---|---|---|\n");
      for (const RemissionRangeRow& r : sensor.remission_by_range) std::printf("| %.1f | %.3f | %.3f |\n", r.range, r.gain, r.zero);
    }
    std::printf("\nremission of consecutive firings alternates by a factor e^+-%.3f%s\n", fitted_parity,
                parity ? " (remission_parity)" : "");
    if (range_noise)
      std::printf("range noise along the real lasers (within 10 m): %.4f m (range_noise_std)\n", fitted_noise);
    else
      std::printf("range noise along the real lasers (within 10 m): %.4f m (range_noise_std stays the base's %.4f)\n",
                  fitted_noise, base_noise);
    std::printf("lost returns along the real lasers: %zu runs in %zu firings, %.1f returns per run%s\n", real_runs.runs,
                real_runs.firings, real_runs.meanLength(), drop_runs ? " (drop_run_length)" : "");
    std::printf("wrote %s (%d real scans, remission transfer for %zu classes, remission by range in %zu rows)\n", out.c_str(),
                fit.scans_used, transferred.size(), sensor.remission_by_range.size());
    return 0;
  });
}
