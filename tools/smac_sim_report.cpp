// smac_sim_report: the simulator's realism report. Computes the same statistics (per-class
// point fractions, points per scan, range histogram, things per scan and their point
// counts, mean remission; the range image's fill per row, the lasers' elevations, remission
// distributions per class, ray drop by range and by class; per class the height profile,
// local surface orientation and roughness) for real scans and for simulated ones, prints
// them side by side as Markdown tables (docs/simulator.md quotes them), checks the realism
// thresholds (PASS / FAIL lines) and renders a real and a simulated range image.
#include <atomic>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include <boost/program_options.hpp>

#include "common/parse_options.h"
#include "common/progress_bar.h"
#include "common/ego_speed_option.h"
#include "common/scene_option.h"
#include "common/tool_main.h"
#include "pcl_smac/core/io/atomic_file.h"
#include "pcl_smac/core/io/dataset.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/eval/image_output.h"
#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/eval/range_figure.h"
#include "pcl_smac/sim/scan_statistics.h"
#include "pcl_smac/sim/shape_statistics.h"
#include "pcl_smac/sim/simulator.h"

namespace po = boost::program_options;
using namespace pcl_smac;

namespace {

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// The median (minimum to maximum) over the scans of their seams ahead or behind.
std::string seamSummary(const std::vector<sim::ScanSeam>& seams, bool behind) {
  if (seams.empty()) return "-";
  std::vector<double> v;
  for (const sim::ScanSeam& s : seams) v.push_back(behind ? s.behind_m : s.ahead_m);
  std::sort(v.begin(), v.end());
  return fmt("%+.2f", v[v.size() / 2]) + " (" + fmt("%+.2f", v.front()) + " to " + fmt("%+.2f", v.back()) + ")";
}

std::string summary(const std::vector<std::size_t>& v) {
  if (v.empty()) return "-";
  return fmt("%.0f", sim::quantile(v, 0.5)) + " (" + fmt("%.0f", sim::quantile(v, 0.05)) + "-" +
         fmt("%.0f", sim::quantile(v, 0.95)) + ")";
}

std::string report(const sim::ScanStatistics& real, const sim::ScanStatistics& simu, const ClassConfig& config,
                   const std::string& real_name, const std::string& sim_name) {
  std::ostringstream o;
  o << "| statistic | " << real_name << " | " << sim_name << " |\n|---|---|---|\n";
  o << "| scans | " << real.scans() << " | " << simu.scans() << " |\n";
  o << "| points per scan, median (5-95 %) | " << summary(real.pointsPerScan()) << " | " << summary(simu.pointsPerScan())
    << " |\n";
  o << "| things per scan, median (5-95 %) | " << summary(real.thingsPerScan()) << " | " << summary(simu.thingsPerScan())
    << " |\n";
  o << "| points per thing, median (5-95 %) | " << summary(real.thingPoints()) << " | " << summary(simu.thingPoints())
    << " |\n\n";
  o << "Per-class point fractions (raw ids; % of all points; the last fraction column is the `content` of semantic-kitti.yaml, the whole dataset) and mean remission:\n\n";
  o << "| raw id | class | train id | " << real_name << " % | " << sim_name
    << " % | SemanticKITTI content % | remission " << real_name << " | remission " << sim_name
    << " |\n|---|---|---|---|---|---|---|---|\n";
  std::map<std::uint32_t, bool> ids;
  for (const auto& kv : config.content())
    if (kv.second > 0.0) ids[kv.first] = true;
  for (const auto& kv : real.rawCounts()) ids[kv.first] = true;
  for (const auto& kv : simu.rawCounts()) ids[kv.first] = true;
  const auto rr = real.meanRemission(), rs = simu.meanRemission();
  auto frac = [](const sim::ScanStatistics& s, std::uint32_t id) {
    const auto it = s.rawCounts().find(id);
    return it == s.rawCounts().end() || s.totalPoints() == 0 ? 0.0 : 100.0 * it->second / s.totalPoints();
  };
  auto rem = [](const std::map<std::uint32_t, double>& m, std::uint32_t id) {
    const auto it = m.find(id);
    return it == m.end() ? std::string("-") : fmt("%.3f", it->second);
  };
  for (const auto& kv : ids)
    o << "| " << kv.first << " | " << config.rawName(kv.first) << " | " << config.toTrain(kv.first) << " | "
      << fmt("%.2f", frac(real, kv.first)) << " | " << fmt("%.2f", frac(simu, kv.first)) << " | "
      << (config.content().count(kv.first) ? fmt("%.2f", 100.0 * config.content().at(kv.first)) : std::string("-"))
      << " | " << rem(rr, kv.first)
      << " | " << rem(rs, kv.first) << " |\n";
  o << "\nScans in which each train class occurs:\n\n| train id | class | " << real_name << " | " << sim_name
    << " |\n|---|---|---|---|\n";
  for (int t = 0; t < config.numClasses(); ++t) {
    auto count = [t](const sim::ScanStatistics& s) {
      const auto it = s.trainScans().find(t);
      return it == s.trainScans().end() ? std::size_t{0} : it->second;
    };
    o << "| " << t << " | " << config.trainName(t) << " | " << count(real) << " / " << real.scans() << " | "
      << count(simu) << " / " << simu.scans() << " |\n";
  }
  o << "\nRange histogram (% of points per " << real.binWidth() << " m bin):\n\n| range (m) | " << real_name << " | "
    << sim_name << " |\n|---|---|---|\n";
  for (std::size_t b = 0; b < real.rangeHistogram().size(); ++b) {
    const double w = real.binWidth();
    const std::string name = b + 1 == real.rangeHistogram().size()
                                 ? fmt(">= %.0f", b * w)
                                 : fmt("%.0f", b * w) + "-" + fmt("%.0f", (b + 1) * w);
    auto pct = [b](const sim::ScanStatistics& s) {
      return s.totalPoints() ? 100.0 * s.rangeHistogram()[b] / s.totalPoints() : 0.0;
    };
    o << "| " << name << " | " << fmt("%.2f", pct(real)) << " | " << fmt("%.2f", pct(simu)) << " |\n";
  }
  return o.str();
}


std::string optionalFmt(const char* f, const std::optional<double>& v) { return v ? fmt(f, *v) : std::string("-"); }

std::string rangeImageReport(const sim::RangeImageStatistics& real, const sim::RangeImageStatistics& simu,
                             const ClassConfig& config) {
  std::ostringstream o;
  const SensorParams& proj = real.projection().sensor();
  o << "\n## Range image (" << proj.height << " x " << proj.width << ", fov " << fmt("%+.1f", proj.fov_up_deg) << " / "
    << fmt("%+.1f", proj.fov_down_deg) << " deg)\n\nScans: real " << real.scans() << " (" << real.labelledScans()
    << " labelled), simulated " << simu.scans() << ". Pixel fill: real " << fmt("%.4f", real.pixelFill())
    << ", simulated " << fmt("%.4f", simu.pixelFill()) << ".\n\n";
  o << "Fill per row (share of occupied pixels):\n\n| row | real | simulated | difference |\n|---|---|---|---|\n";
  const auto fr = real.rowFill(), fs = simu.rowFill();
  for (std::size_t r = 0; r < fr.size(); ++r)
    o << "| " << r << " | " << fmt("%.3f", fr[r]) << " | " << fmt("%.3f", fs[r]) << " | " << fmt("%+.3f", fs[r] - fr[r])
      << " |\n";
  o << "\nPer laser (runs in laser order; scans that split into " << real.options().lasers
    << " lasers: real " << real.laserScans() << " / " << real.scans() << ", simulated " << simu.laserScans() << " / "
    << simu.scans() << "): elevation median and standard deviation over a sweep, degrees, mean over the scans:\n\n"
    << "| laser | real median | real std | simulated median | simulated std |\n|---|---|---|---|---|\n";
  const auto er = real.laserElevations(), es = simu.laserElevations();
  auto cell = [](const std::vector<sim::LaserElevation>& e, std::size_t l, bool median) {
    if (l >= e.size() || e[l].points == 0) return std::string("-");
    return fmt(median ? "%+.2f" : "%.3f", median ? e[l].median_deg : e[l].std_deg);
  };
  for (std::size_t l = 0; l < std::max(er.size(), es.size()); ++l)
    o << "| " << l << " | " << cell(er, l, true) << " | " << cell(er, l, false) << " | " << cell(es, l, true) << " | "
      << cell(es, l, false) << " |\n";
  o << "\nWhere the sweep closes (the lowest quarter of the lasers, their rings on the ground; per scan the median "
       "over those lasers of the horizontal range of a laser's first returns less its last, ahead, and of its returns "
       "before the wrap at +-pi less those after it, behind; metres; a scan deskewed while moving jumps by the sweep's "
       "travel where the sweep starts and ends; median over the scans, minimum to maximum):\n\n"
    << "| seam | real | simulated |\n|---|---|---|\n"
    << "| ahead | " << seamSummary(real.seams(), false) << " | " << seamSummary(simu.seams(), false) << " |\n"
    << "| behind | " << seamSummary(real.seams(), true) << " | " << seamSummary(simu.seams(), true) << " |\n";
  o << "\nRemission per train class (labelled scans): total-variation distance of the histograms ("
    << real.options().class_remission_bin << " bins) and the share of zero returns (remission < "
    << real.options().zero_remission << "), and the texture: the correlation of the remission of horizontally adjacent "
       "pixels of the class whose ranges agree within "
    << fmt("%.0f", 100.0 * real.options().drop_range_tolerance)
    << " % (1 smooth, 0 speckled), and the same for vertically adjacent pixels (neighbouring lasers, which differ in "
       "sensitivity on a real sensor):\n\n| class | points real | points simulated | TV distance | zero share real | zero share simulated "
       "| neighbour correlation real | neighbour correlation simulated | vertical neighbour correlation real | vertical neighbour "
       "correlation simulated |\n|---|---|---|---|---|---|---|---|---|---|\n";
  const auto zr = real.zeroRemissionShare(), zs = simu.zeroRemissionShare();
  const auto nr = real.classNeighbourCorrelation(), ns = simu.classNeighbourCorrelation();
  const auto vr = real.classVerticalNeighbourCorrelation(), vs = simu.classVerticalNeighbourCorrelation();
  auto corr = [](const std::map<int, double>& m, int t) {
    const auto it = m.find(t);
    return it == m.end() ? std::string("-") : fmt("%.2f", it->second);
  };
  for (int t = 0; t < config.numClasses(); ++t) {
    if (config.isIgnored(t)) continue;
    const auto ri = real.classRemission().find(t), si = simu.classRemission().find(t);
    const bool hr = ri != real.classRemission().end(), hs = si != simu.classRemission().end();
    if (!hr && !hs) continue;
    o << "| " << config.trainName(t) << " | " << (hr ? ri->second.total() : 0) << " | " << (hs ? si->second.total() : 0)
      << " | " << (hr && hs ? optionalFmt("%.3f", sim::totalVariation(ri->second, si->second)) : std::string("-"))
      << " | " << (hr ? fmt("%.3f", zr.at(t)) : std::string("-")) << " | " << (hs ? fmt("%.3f", zs.at(t)) : std::string("-"))
      << " | " << corr(nr, t) << " | " << corr(ns, t) << " | " << corr(vr, t) << " | " << corr(vs, t) << " |\n";
  }
  o << "\nRemission over all points (" << real.options().all_remission_bin << " bins): TV distance "
    << optionalFmt("%.3f", sim::totalVariation(real.remission(), simu.remission())) << " (real " << real.remission().total()
    << " points, simulated " << simu.remission().total() << ").\n\n";
  o << "Remission by range (all points; the distance from the sensor): median, 90th percentile and zero share (the first bin), real / "
       "simulated, and the TV distance of the histograms:\n\n| range (m) | points real | points simulated | median | q90 | "
       "zero share | TV distance |\n|---|---|---|---|---|---|---|\n";
  const auto& rr = real.remissionByRange();
  const auto& rs = simu.remissionByRange();
  const double rw = real.options().remission_range_bin_width;
  const auto zero = [](const sim::Histogram& h) {
    return h.total() ? fmt("%.3f", static_cast<double>(h.counts()[0]) / h.total()) : std::string("-");
  };
  for (std::size_t b = 0; b < rr.size(); ++b) {
    const std::string name =
        b + 1 == rr.size() ? fmt(">= %.0f", b * rw) : fmt("%.0f", b * rw) + "-" + fmt("%.0f", (b + 1) * rw);
    o << "| " << name << " | " << rr[b].total() << " | " << rs[b].total() << " | "
      << optionalFmt("%.3f", sim::histogramQuantile(rr[b], 0.5)) << " / " << optionalFmt("%.3f", sim::histogramQuantile(rs[b], 0.5))
      << " | " << optionalFmt("%.3f", sim::histogramQuantile(rr[b], 0.9)) << " / "
      << optionalFmt("%.3f", sim::histogramQuantile(rs[b], 0.9)) << " | " << zero(rr[b]) << " / " << zero(rs[b]) << " | "
      << optionalFmt("%.3f", sim::totalVariation(rr[b], rs[b])) << " |\n";
  }
  o << "\nRay drop by range (range image; a run of at most " << real.options().drop_max_gap
    << " empty pixels in a row between two valid pixels whose ranges agree within "
    << fmt("%.0f", 100.0 * real.options().drop_range_tolerance)
    << " % is that many dropped rays at their mean range):\n\n| range (m) | real drop | simulated drop | real returned | simulated returned |\n|---|---|---|---|---|\n";
  const auto& dr = real.rayDrop();
  const auto& ds = simu.rayDrop();
  const double w = real.options().drop_bin_width;
  for (std::size_t b = 0; b < dr.size(); ++b) {
    const std::string name =
        b + 1 == dr.size() ? fmt(">= %.0f", b * w) : fmt("%.0f", b * w) + "-" + fmt("%.0f", (b + 1) * w);
    o << "| " << name << " | " << fmt("%.4f", dr[b].rate()) << " | " << fmt("%.4f", ds[b].rate()) << " | "
      << dr[b].returned << " | " << ds[b].returned << " |\n";
  }
  o << "\nRay drop per train class (labelled scans, all ranges; a dropped run counts for its nearer neighbour's class):\n\n"
    << "| class | real drop | simulated drop | real returned | simulated returned |\n|---|---|---|---|---|\n";
  const auto &cr = real.classRayDrop(), &cs = simu.classRayDrop();
  for (int t = 0; t < config.numClasses(); ++t) {
    const auto ri = cr.find(t), si = cs.find(t);
    if (ri == cr.end() && si == cs.end()) continue;
    const sim::RayDropBin a = ri == cr.end() ? sim::RayDropBin{} : ri->second, b = si == cs.end() ? sim::RayDropBin{} : si->second;
    o << "| " << config.trainName(t) << " | " << (a.returned ? fmt("%.4f", a.rate()) : std::string("-")) << " | "
      << (b.returned ? fmt("%.4f", b.rate()) : std::string("-")) << " | " << a.returned << " | " << b.returned << " |\n";
  }
  return o.str();
}

std::string shapeReport(const sim::ClassShapeStatistics& real, const sim::ClassShapeStatistics& simu,
                        const ClassConfig& config) {
  std::ostringstream o;
  const sim::ShapeStatisticsOptions& opt = real.options();
  o << "\nShape per train class (labelled scans): height above the nominal ground (" << opt.height_bin
    << " m bins), |n_z| of the local plane of each pixel's 3 x 3 neighbours on the same surface (" << opt.verticality_bin
    << " bins; 1 horizontal, 0 vertical) and the neighbours' RMS distance from it (roughness, " << opt.roughness_bin
    << " m bins), the horizontal distance from the sensor (" << opt.distance_bin
    << " m bins), and the second difference of range along a laser within " << opt.along_laser_max_range
    << " m (|r(i-1) - 2 r(i) + r(i+1)| of consecutive points, " << opt.along_laser_bin
    << " m bins; 1.65 x the range noise on a plane): total-variation distance and quantiles, real / simulated:\n\n"
    << "| class | height TV | height median (m) | height q90 (m) | n_z TV | n_z median | roughness TV | roughness median (m) "
       "| distance TV | distance q10 (m) | distance median (m) | along-laser TV | along-laser median (m) |\n"
    << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  auto pair = [](const char* f, const std::optional<double>& a, const std::optional<double>& b) {
    return optionalFmt(f, a) + " / " + optionalFmt(f, b);
  };
  for (int t = 0; t < config.numClasses(); ++t) {
    if (config.isIgnored(t)) continue;
    const auto ri = real.classes().find(t), si = simu.classes().find(t);
    if (ri == real.classes().end() || si == simu.classes().end()) continue;
    const auto &a = ri->second, &b = si->second;
    const double h0 = opt.height_min;
    o << "| " << config.trainName(t) << " | " << optionalFmt("%.3f", sim::totalVariation(a.height, b.height)) << " | "
      << pair("%.2f", sim::histogramQuantile(a.height, 0.5, h0), sim::histogramQuantile(b.height, 0.5, h0)) << " | "
      << pair("%.2f", sim::histogramQuantile(a.height, 0.9, h0), sim::histogramQuantile(b.height, 0.9, h0)) << " | "
      << optionalFmt("%.3f", sim::totalVariation(a.verticality, b.verticality)) << " | "
      << pair("%.2f", sim::histogramQuantile(a.verticality, 0.5), sim::histogramQuantile(b.verticality, 0.5)) << " | "
      << optionalFmt("%.3f", sim::totalVariation(a.roughness, b.roughness)) << " | "
      << pair("%.3f", sim::histogramQuantile(a.roughness, 0.5), sim::histogramQuantile(b.roughness, 0.5)) << " | "
      << optionalFmt("%.3f", sim::totalVariation(a.distance, b.distance)) << " | "
      << pair("%.1f", sim::histogramQuantile(a.distance, 0.1), sim::histogramQuantile(b.distance, 0.1)) << " | "
      << pair("%.1f", sim::histogramQuantile(a.distance, 0.5), sim::histogramQuantile(b.distance, 0.5)) << " | "
      << optionalFmt("%.3f", sim::totalVariation(a.along_laser, b.along_laser)) << " | "
      << pair("%.3f", sim::histogramQuantile(a.along_laser, 0.5), sim::histogramQuantile(b.along_laser, 0.5)) << " |\n";
  }
  return o.str();
}

std::string checksReport(const std::vector<sim::RealismCheck>& checks) {
  std::ostringstream o;
  o << "\n## Realism checks (simulated against real)\n\n```\n";
  for (const auto& c : checks)
    o << (c.pass ? "PASS " : "FAIL ") << c.name << ": " << optionalFmt("%.3f", c.value) << " (limit " << fmt("%.2f", c.limit)
      << ")" << (c.value ? "" : " no points on one side") << "\n";
  o << "```\n";
  return o.str();
}

/// A real range image above a simulated one, coloured by depth, rows repeated so they show,
/// with a title, axes and the depth key; its texts go to PATH_text.txt.
void writeRangeImages(const std::string& path, const sim::RangeImageStatistics& real, const sim::RangeImageStatistics& simu,
                      const std::string& sensor_name, std::uint64_t seed) {
  if (real.scans() == 0 || simu.scans() == 0) throw Error("--png needs real scans (--real) and simulated ones");
  RangeFigureOptions fo;
  fo.title = "range images projected on " + real.projection().sensor().name + ": a real scan above a simulated one";
  fo.row_scale = std::max(1, 256 / std::max(1, real.firstImage().height));
  const std::vector<RangeFigurePanel> panels{
      {"real: the first scan of --real", colorizeRange(real.firstImage())},
      {"simulated: " + sensor_name + ", seed " + std::to_string(seed), colorizeRange(simu.firstImage())}};
  RangeFigure figure;
  try {
    figure = renderRangeFigure(panels, fo);
  } catch (const Error& e) {
    throw fileError(path, e.what());  // the figure cannot be drawn, so this output cannot be written
  }
  writeRangeFigure(figure, path, tools::withSuffix(path, "_text.txt"));
}

}  // namespace

int main(int argc, char** argv) {
  return tools::runTool("smac_sim_report", [&]() {
    std::vector<std::string> real_roots;
    std::string sensor_name, projection_name, scene_path, out, png;
    double ego_speed_max = 0.0;
    int scans = 100, threads = 0;
    std::uint64_t seed = 1;
    po::options_description opts("Usage: smac_sim_report [options]");
    opts.add_options()("help,h", "show this help")
        ("real", po::value(&real_roots)->multitoken()->composing(),
         "real scan roots, any number: SemanticKITTI (sequences/NN/velodyne, labels), flat (velodyne, labels) or a folder of .bin / .pcd (unlabelled)")
        ("scans", po::value(&scans)->default_value(100), "simulated scans to draw")
        ("seed", po::value(&seed)->default_value(1), "first seed (scans use seed, seed+1, ...)")
        ("sensor", po::value(&sensor_name)->default_value("hdl64"), "simulated sensor: preset or YAML file")
        ("projection", po::value(&projection_name), "range image of the statistics, both sides: preset or YAML file (default: --sensor)")
        ("threads", po::value(&threads)->default_value(0), "worker threads (0: all cores)")
        ("png", po::value(&png), "write a real (top) and a simulated (bottom) range image to this PNG")
        ("out", po::value(&out), "also write the Markdown report to this file");
    tools::addSceneOption(opts, scene_path);
    tools::addEgoSpeedOption(opts, ego_speed_max);
    const std::optional<po::variables_map> vm = tools::parseOptions(argc, argv, opts);
    if (!vm) return 0;  // --help
    if (scans < 1) throw tools::UsageError{"--scans must be at least 1"};
    const ClassConfig config = ClassConfig::loadDefault();
    const SensorParams sensor = SensorParams::fromNameOrFile(sensor_name);
    const SensorParams projection = projection_name.empty() ? sensor : SensorParams::fromNameOrFile(projection_name);
    sim::ScanStatistics real, simu;
    sim::RangeImageStatistics real_image(projection), simu_image(projection);
    sim::ClassShapeStatistics real_shape(projection), simu_shape(projection);
    for (const std::string& root : real_roots)
      for (const ScanFile& file : listScanFiles(root)) {
        for (const std::string& output : {out, png, png.empty() ? png : tools::withSuffix(png, "_text.txt")})
          if (!output.empty()) {
            tools::refuseOverwrite(file.scan, output);
            if (!file.labels.empty()) tools::refuseOverwrite(file.labels, output);
          }
        Cloud cloud;
        readCloud(file.scan, cloud);
        std::vector<std::uint32_t> labels;
        if (!file.labels.empty()) {
          labels = readLabels(file.labels, static_cast<long long>(cloud.size()));
          real.add(cloud, labels, config);
        }
        real_image.add(cloud, labels, config);
        real_shape.add(cloud, labels, config);
      }
    sim::SimulatorParams params;
    params.sensor = sensor;
    params.scene = tools::sceneFromOption(scene_path);
    params.deskew = !sensor.lasers.empty();  // a fitted sensor is simulated like SemanticKITTI's scans, as in training
    tools::applyEgoSpeedOption(params, ego_speed_max);
    const sim::Simulator simulator(params);
    std::vector<sim::SimulatedScan> results(static_cast<std::size_t>(scans));
    std::atomic<int> next{0};
    tools::ProgressBar bar("simulating", static_cast<std::size_t>(scans), "scans");
    const int n_threads = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    std::vector<std::thread> pool;
    for (int t = 0; t < n_threads; ++t)
      pool.emplace_back([&]() {
        for (int i = next++; i < scans; i = next++) {
          results[static_cast<std::size_t>(i)] = simulator.scan(seed + static_cast<std::uint64_t>(i));
          bar.advance();
        }
      });
    for (auto& t : pool) t.join();
    bar.finish();
    for (const auto& s : results) {
      simu.add(s.cloud, s.labels, config);
      simu_image.add(s.cloud, s.labels, config);
      simu_shape.add(s.cloud, s.labels, config);
    }
    std::string text = report(real, simu, config, "real", "simulated") + rangeImageReport(real_image, simu_image, config) +
                       shapeReport(real_shape, simu_shape, config);
    if (real_image.scans() > 0) text += checksReport(sim::checkRealism(real_image, simu_image, config));
    std::cout << text;
    if (!png.empty()) writeRangeImages(png, real_image, simu_image, sensor_name, seed);
    if (!out.empty()) writeFileAtomic(out, text.data(), text.size());
    return 0;
  });
}
