// smac_swap_channels: which input of the real frames a model's sim-to-real gap lives in.
// Each swap replaces one input of every labelled real frame by its simulated counterpart
// (remission drawn from the simulator's remission of the point's true class, each laser
// flattened to one elevation, ...), then the frames go through the normal pipeline and the
// project's evaluator. One table row per swap, the unswapped baseline first
// (docs/simulator.md, "Realism report and channel swaps").
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <sstream>

#include <boost/algorithm/string.hpp>
#include <boost/program_options.hpp>

#include "common/parse_options.h"
#include "common/progress_bar.h"
#include "common/ego_speed_option.h"
#include "common/scene_option.h"
#include "common/tool_main.h"
#include "pcl_smac/core/io/atomic_file.h"
#include "pcl_smac/core/io/data_paths.h"
#include "pcl_smac/core/io/dataset.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/core/range/laser_runs.h"
#include "pcl_smac/core/eval/panoptic_evaluator.h"
#include "pcl_smac/core/pipeline/panoptic_pipeline.h"
#include "pcl_smac/net/net_backend.h"
#include "pcl_smac/sim/scan_statistics.h"
#include "pcl_smac/sim/simulator.h"

namespace po = boost::program_options;
using namespace pcl_smac;

namespace {

/// A labelled real frame.
struct Frame {
  std::string name;
  Cloud cloud;
  std::vector<std::uint32_t> labels;
};

/// Remission values per train class, and all of them, to draw from.
struct RemissionPool {
  std::map<int, std::vector<float>> by_class;
  std::vector<float> all;
  void add(const Cloud& cloud, const std::vector<std::uint32_t>& labels, const ClassConfig& config, double scale) {
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const float v = static_cast<float>(cloud[i].intensity * scale);
      if (!std::isfinite(v)) continue;
      all.push_back(v);
      const int t = config.toTrain(semanticOf(labels[i]));
      if (t > 0) by_class[t].push_back(v);  // train id 0 (unlabelled) draws from all points
    }
  }
  /// The values of a class, or of all points when the class has none.
  const std::vector<float>& of(int train) const {
    const auto it = by_class.find(train);
    return it == by_class.end() || it->second.empty() ? all : it->second;
  }
};

/// What the swaps need from the simulated scans and the real frames.
struct Reference {
  RemissionPool sim, real;
  double sim_mean = 0;                  ///< mean simulated remission over all points
  std::vector<double> sim_laser_deg;    ///< the simulator's median elevation per laser
  double scale = 1;                     ///< remission = stored intensity * scale (the model's projection)
};

/// One swap: its name, what it does, and how it changes a frame (false: not applicable to
/// this frame, which is then scored unchanged).
struct Swap {
  std::string name, description;
  std::function<bool(Cloud&, const std::vector<std::uint32_t>&, std::mt19937_64&)> apply;
};

void drawRemission(Cloud& cloud, const std::vector<std::uint32_t>& labels, const RemissionPool& pool,
                   const ClassConfig& config, double scale, std::mt19937_64& rng) {
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::vector<float>& values = pool.of(config.toTrain(semanticOf(labels[i])));
    if (values.empty()) continue;
    std::uniform_int_distribution<std::size_t> pick(0, values.size() - 1);
    cloud[i].intensity = static_cast<float>(values[pick(rng)] / scale);
  }
}

/// Moves every point of each laser to elevation `target(laser)` at its own range and azimuth.
/// False when the frame does not split into `lasers` lasers.
bool flattenLasers(Cloud& cloud, std::size_t lasers, const std::function<double(std::size_t, const sim::LaserElevation&)>& target) {
  const std::vector<LaserRun> runs = splitLaserRuns(cloud);
  if (runs.size() != lasers) return false;
  const std::vector<sim::LaserElevation> own = sim::laserElevations(cloud, runs);
  for (std::size_t l = 0; l < runs.size(); ++l) {
    const double el = target(l, own[l]) * M_PI / 180.0;
    for (std::size_t i = runs[l].begin; i < runs[l].end; ++i) {
      auto& p = cloud[i];
      const double r = std::sqrt(double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z);
      if (!std::isfinite(r)) continue;
      const double az = std::atan2(p.y, p.x);
      p.x = static_cast<float>(r * std::cos(el) * std::cos(az));
      p.y = static_cast<float>(r * std::cos(el) * std::sin(az));
      p.z = static_cast<float>(r * std::sin(el));
    }
  }
  return true;
}

std::vector<Swap> allSwaps(const Reference& ref, const ClassConfig& config) {
  // Lasers are expected as many as the simulator's (read when a swap runs).
  auto remissionSim = [&ref, &config](Cloud& c, const std::vector<std::uint32_t>& l, std::mt19937_64& rng) {
    drawRemission(c, l, ref.sim, config, ref.scale, rng);
    return true;
  };
  auto elevationSim = [&ref](Cloud& c, const std::vector<std::uint32_t>&, std::mt19937_64&) {
    return flattenLasers(c, ref.sim_laser_deg.size(), [&ref](std::size_t l, const sim::LaserElevation&) { return ref.sim_laser_deg[l]; });
  };
  return {
      {"none", "the real frames as they are", [](Cloud&, const std::vector<std::uint32_t>&, std::mt19937_64&) { return true; }},
      {"remission-sim", "each point's remission drawn from the simulator's remission of its true class", remissionSim},
      {"remission-real-class",
       "each point's remission drawn from the real frames' remission of its true class (the control: what knowing the class adds)",
       [&ref, &config](Cloud& c, const std::vector<std::uint32_t>& l, std::mt19937_64& rng) {
         drawRemission(c, l, ref.real, config, ref.scale, rng);
         return true;
       }},
      {"remission-constant", "every remission set to the simulator's mean remission",
       [&ref](Cloud& c, const std::vector<std::uint32_t>&, std::mt19937_64&) {
         for (auto& p : c) p.intensity = static_cast<float>(ref.sim_mean / ref.scale);
         return true;
       }},
      {"elevation-own", "each laser's points moved to the laser's own median elevation (range and azimuth kept)",
       [&ref](Cloud& c, const std::vector<std::uint32_t>&, std::mt19937_64&) {
         return flattenLasers(c, ref.sim_laser_deg.size(), [](std::size_t, const sim::LaserElevation& e) { return e.median_deg; });
       }},
      {"elevation-sim", "each laser's points moved to the simulator's median elevation of that laser", elevationSim},
      {"remission-sim+elevation-sim", "both swaps above",
       [remissionSim, elevationSim](Cloud& c, const std::vector<std::uint32_t>& l, std::mt19937_64& rng) {
         remissionSim(c, l, rng);
         return elevationSim(c, l, rng);
       }},
  };
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  return tools::runTool("smac_swap_channels", [&]() {
    std::string model, sensor_name, scene_path, swaps_text, out;
    double ego_speed_max = 0.0;
    std::vector<std::string> real_roots;
    int sim_scans = 20, threads = 1, max_frames = 0;
    std::uint64_t sim_seed = 1, seed = 1;
    po::options_description opts("Usage: smac_swap_channels [MODEL.smac] --real ROOT... [options]");
    opts.add_options()("help,h", "show this help")
        ("model", po::value(&model), "model file (default: the shipped <data>/models/default.smac)")
        ("real", po::value(&real_roots)->multitoken()->composing(),
         "real scan roots, any number (SemanticKITTI, flat velodyne/labels or plain folders); labelled frames are scored")
        ("swaps", po::value(&swaps_text), "comma-separated swaps (default: all; 'none' is always scored first)")
        ("sim-scans", po::value(&sim_scans)->default_value(20), "simulated scans the simulated channels are taken from")
        ("sim-seed", po::value(&sim_seed)->default_value(1), "first seed of those scans")
        ("sensor", po::value(&sensor_name)->default_value("hdl64"), "simulated sensor: preset or YAML file")
        ("seed", po::value(&seed)->default_value(1), "seed of the random draws of the swaps")
        ("max-frames", po::value(&max_frames)->default_value(0), "score at most this many labelled frames (0: all)")
        ("threads", po::value(&threads)->default_value(1), "LibTorch threads")
        ("out", po::value(&out), "also write the Markdown table to this file");
    tools::addSceneOption(opts, scene_path);
    tools::addEgoSpeedOption(opts, ego_speed_max);
    po::positional_options_description pos;
    pos.add("model", 1);
    const std::optional<po::variables_map> vm = tools::parseOptions(argc, argv, opts, &pos);
    if (!vm) return 0;  // --help
    if (real_roots.empty()) throw tools::UsageError{"need --real ROOT (labelled real frames)"};
    if (sim_scans < 1) throw tools::UsageError{"--sim-scans must be at least 1"};
    const ClassConfig classes = ClassConfig::loadDefault();

    // The swaps read `ref` when they run, after it is filled below; the names are checked first.
    Reference ref;
    std::vector<Swap> swaps = allSwaps(ref, classes);
    if (!swaps_text.empty()) {
      std::vector<std::string> names;
      boost::split(names, swaps_text, boost::is_any_of(","));
      std::vector<Swap> chosen{swaps.front()};
      for (const std::string& n : names) {
        if (n == "none") continue;
        const auto it = std::find_if(swaps.begin(), swaps.end(), [&n](const Swap& s) { return s.name == n; });
        if (it == swaps.end()) {
          std::string known;
          for (const auto& s : swaps) known += " " + s.name;
          throw tools::UsageError{"unknown swap '" + n + "'; known:" + known};
        }
        chosen.push_back(*it);
      }
      swaps = chosen;
    }

    std::vector<Frame> frames;
    std::size_t unlabelled = 0;
    for (const std::string& root : real_roots)
      for (const ScanFile& file : listScanFiles(root)) {
        if (file.labels.empty()) {
          ++unlabelled;
          continue;
        }
        if (max_frames > 0 && frames.size() >= static_cast<std::size_t>(max_frames)) continue;
        if (!out.empty()) {
          tools::refuseOverwrite(file.scan, out);
          tools::refuseOverwrite(file.labels, out);
        }
        Frame f;
        f.name = file.labels;
        readCloud(file.scan, f.cloud);
        f.labels = readLabels(file.labels, static_cast<long long>(f.cloud.size()));
        frames.push_back(std::move(f));
      }
    if (frames.empty()) throw Error("no labelled real frames under the --real roots");

    if (model.empty()) model = dataFile("models/default.smac");
    auto loaded = net::readModel(model, classes.numClasses());
    const net::ModelInfo info = loaded.info;
    auto backend = std::make_shared<net::NetBackend>(std::move(loaded), model);
    backend->setNumberOfThreads(threads);
    const PanopticParams params = net::pipelineParams(info);
    const PanopticPipeline pipeline(backend, classes, params, info.sensor);

    // The simulated side: remission per class and the lasers' median elevations.
    ref.scale = info.sensor.intensity_scale;
    sim::SimulatorParams sp;
    sp.sensor = SensorParams::fromNameOrFile(sensor_name);
    sp.scene = tools::sceneFromOption(scene_path);
    sp.deskew = !sp.sensor.lasers.empty();  // as in training
    tools::applyEgoSpeedOption(sp, ego_speed_max);
    const sim::Simulator simulator(sp);
    sim::RangeImageStatistics sim_stats(info.sensor);
    {
      tools::ProgressBar bar("simulating", static_cast<std::size_t>(sim_scans), "scans");
      for (int i = 0; i < sim_scans; ++i) {
        const sim::SimulatedScan s = simulator.scan(sim_seed + static_cast<std::uint64_t>(i));
        ref.sim.add(s.cloud, s.labels, classes, sp.sensor.intensity_scale);
        sim_stats.add(s.cloud, s.labels, classes);
        bar.advance();
      }
      bar.finish();
    }
    for (const Frame& f : frames) ref.real.add(f.cloud, f.labels, classes, ref.scale);
    double sum = 0;
    for (float v : ref.sim.all) sum += v;
    ref.sim_mean = ref.sim.all.empty() ? 0.0 : sum / static_cast<double>(ref.sim.all.size());
    if (sim_stats.laserScans() == 0)
      throw Error("no simulated scan split into " + std::to_string(sim_stats.options().lasers) + " lasers (sensor " + sp.sensor.name + ")");
    for (const auto& e : sim_stats.laserElevations()) ref.sim_laser_deg.push_back(e.median_deg);


    const std::vector<std::string> shown{"car", "road", "sidewalk", "building", "vegetation", "terrain"};
    std::ostringstream table;
    table << "Model " << model << "; " << frames.size() << " labelled real frames (" << unlabelled
          << " unlabelled skipped); simulated channels from " << sim_scans << " scans (seeds " << sim_seed << "..), sensor "
          << sp.sensor.name << "; draws seeded with " << seed << ".\n\n| swap | mIoU | PQ | PQ-things |";
    for (const auto& n : shown) table << " " << n << " IoU |";
    table << " frames swapped |\n|---|---|---|---|";
    for (std::size_t k = 0; k <= shown.size(); ++k) table << "---|";
    table << "\n";
    tools::ProgressBar bar("scoring", swaps.size() * frames.size(), "frames");
    for (std::size_t s = 0; s < swaps.size(); ++s) {
      PanopticEvaluator evaluator(classes);
      std::size_t swapped = 0;
      for (std::size_t f = 0; f < frames.size(); ++f) {
        std::mt19937_64 rng(seed * 1000003ULL + s * 7919ULL + f);
        Cloud cloud = frames[f].cloud;
        swapped += swaps[s].apply(cloud, frames[f].labels, rng) ? 1 : 0;
        evaluator.addScan(pipeline.segment(cloud).labels, frames[f].labels, "prediction", frames[f].name);
        bar.advance();
      }
      const PanopticResults r = evaluator.results();
      table << "| " << swaps[s].name << " | " << fmt("%.3f", r.miou) << " | " << fmt("%.3f", r.pq) << " | "
            << fmt("%.3f", r.pq_things) << " |";
      for (const auto& n : shown) table << " " << fmt("%.3f", r.byName(n).iou) << " |";
      table << " " << swapped << " / " << frames.size() << " |\n";
    }
    bar.finish();
    table << "\n";
    for (const auto& s : swaps) table << "- `" << s.name << "`: " << s.description << "\n";
    const std::string text = table.str();
    std::cout << text;
    if (!out.empty()) writeFileAtomic(out, text.data(), text.size());
    return 0;
  });
}
