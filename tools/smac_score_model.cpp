// smac_score_model: scores a model file with the core pipeline (BEV grid, SMA, BFS, KNN,
// voting) and the project's evaluator, on held-out simulated scans (seeds disjoint from
// training's) and/or the labelled scans of a SemanticKITTI directory.
#include <algorithm>
#include <cstdio>
#include <utility>
#include <vector>
#include <memory>
#include <optional>

#include <boost/program_options.hpp>

#include "common/parse_options.h"
#include "common/progress_bar.h"
#include "common/scene_option.h"
#include "common/tool_main.h"
#include "pcl_smac/core/io/read_file.h"
#include "pcl_smac/core/io/dataset.h"
#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/core/eval/panoptic_evaluator.h"
#include "pcl_smac/core/pipeline/panoptic_pipeline.h"
#include "pcl_smac/net/net_backend.h"
#ifdef PCL_SMAC_HAVE_SIM
#include "pcl_smac/sim/simulator.h"
#endif

namespace po = boost::program_options;
using namespace pcl_smac;

namespace {
void print(const char* what, const PanopticResults& r) {
  std::printf("%s: %lld scans  PQ %.4f  SQ %.4f  RQ %.4f  PQ-things %.4f  PQ-stuff %.4f  PQ-dagger %.4f  mIoU %.4f\n",
              what, r.scans, r.pq, r.sq, r.rq, r.pq_things, r.pq_stuff, r.pq_dagger, r.miou);
  for (const auto& c : r.classes)
    if (c.tp + c.fn > 0 || c.sem_tp + c.sem_fn > 0)
      std::printf("  %-14s PQ %.3f  IoU %.3f  tp %lld fp %lld fn %lld\n", c.name.c_str(), c.pq, c.iou, c.tp, c.fp, c.fn);
}

// Where each ground-truth class's points went: the predicted classes that took at least 5 %
// of them, largest first (the rows of the evaluator's confusion matrix, read by column).
void printConfusion(const ClassConfig& classes, const PanopticEvaluator& evaluator) {
  const int C = evaluator.numClasses();
  const std::vector<long long>& conf = evaluator.confusion();
  std::printf("  where each true class went (predicted share of its points, >= 5 %%):\n");
  for (int gt = 0; gt < C; ++gt) {
    if (classes.isIgnored(gt)) continue;
    long long total = 0;
    for (int pred = 0; pred < C; ++pred) total += conf[static_cast<std::size_t>(pred) * C + gt];
    if (total == 0) continue;
    std::vector<std::pair<long long, int>> shares;
    for (int pred = 0; pred < C; ++pred) shares.emplace_back(conf[static_cast<std::size_t>(pred) * C + gt], pred);
    std::sort(shares.begin(), shares.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    std::printf("    %-14s %9lld points ->", classes.trainName(gt).c_str(), total);
    for (const auto& [count, pred] : shares) {
      const double share = static_cast<double>(count) / static_cast<double>(total);
      if (share < 0.05) break;
      std::printf(" %s %.2f", pred == 0 ? "unlabelled" : classes.trainName(pred).c_str(), share);
    }
    std::printf("\n");
  }
}
}  // namespace

int main(int argc, char** argv) {
  return tools::runTool("smac_score_model", [&]() {
    std::string model, params_file, sim_sensor, scene_path;
    std::vector<std::string> kitti;
    int sim_scans = 0, threads = 2;
    unsigned long long seed0 = 2000000000ULL;
    float bfs_radius = -1;
    bool use_knn = true;
    bool reference = false, confusion = false, mirror_average = false;
    po::options_description opts("Usage: smac_score_model MODEL.smac [--sim N] [--kitti ROOT ...] [options]");
    opts.add_options()("help,h", "show this help")
        ("model", po::value(&model), "model file")
        ("sim", po::value(&sim_scans)->default_value(0), "number of held-out simulated scans")
        ("sim-seed", po::value(&seed0)->default_value(2000000000ULL), "first simulator seed (training uses 1..1e9, its validation 1e9..)")
        ("sim-sensor", po::value(&sim_sensor),
         "simulate with this sensor (preset or YAML) instead of the one stored in the model: to score models trained on "
         "different simulators on the same scans")
        ("kitti", po::value(&kitti)->multitoken(),
         "roots of real labelled scans (SemanticKITTI or flat velodyne/labels layout), one row each and pooled")
        ("bfs-radius", po::value(&bfs_radius)->default_value(-1.0f), "one BFS radius for every class (default: the pipeline's per-class radii, the model's for the rest)")
        ("knn", po::value(&use_knn)->default_value(true), "KNN label transfer to points (else pixel lookup)")
        ("reference", po::bool_switch(&reference), "the reference path: the network without the inference optimisations, the straightforward KNN vote (to compare scores with the fast path)")
        ("mirror-average", po::bool_switch(&mirror_average),
         "also run the network on each scan mirrored left to right and average the two passes (test-time mirroring)")
        ("confusion", po::bool_switch(&confusion), "also print, for each true class, the classes its points were predicted as")
        ("params", po::value(&params_file), "pipeline parameters YAML (PanopticParams keys), applied last")
        ("threads", po::value(&threads)->default_value(2), "LibTorch threads");
    tools::addSceneOption(opts, scene_path);
    po::positional_options_description pos;
    pos.add("model", 1);
    const std::optional<po::variables_map> vm = tools::parseOptions(argc, argv, opts, &pos);
    if (!vm) return 0;  // --help
    if (model.empty()) throw tools::UsageError{"need MODEL.smac"};
    if (sim_scans <= 0 && kitti.empty()) throw tools::UsageError{"need --sim N and/or --kitti ROOT"};
    const ClassConfig classes = ClassConfig::loadDefault();
    auto loaded = net::readModel(model, classes.numClasses());
    const net::ModelInfo info = loaded.info;
    net::NetInferenceOptions inference = reference ? net::NetInferenceOptions::reference() : net::NetInferenceOptions();
    inference.mirror_average = mirror_average;
    auto backend = std::make_shared<net::NetBackend>(std::move(loaded), model, inference);
    backend->setNumberOfThreads(threads);
    PanopticParams params = net::pipelineParams(info);
    if (bfs_radius > 0) params.instance.bfs_radius = bfs_radius;
    if (bfs_radius > 0) params.instance.bfs_radius_by_class.clear();  // one radius asked for: for every class
    params.use_knn = use_knn;
    params.knn.reference = reference;
    if (!params_file.empty()) {
      params = PanopticParams::parse(readWholeFile(params_file, "pipeline parameters file"), params_file, params);
    }
    const PanopticPipeline pipeline(backend, classes, params, info.sensor);
    std::printf("model %s: %s; BFS radius %.2f m%s%s\n", model.c_str(), info.config.describe().c_str(),
                params.instance.bfs_radius, mirror_average ? "; test-time mirroring" : "",
                info.batch_norm_statistics == net::ModelInfo::BatchNormStatistics::kScan
                    ? "; per-scan BatchNorm statistics"
                    : "");
    for (const auto& [name, r] : params.instance.bfs_radius_by_class) std::printf("  BFS radius of %s: %.2f m\n", name.c_str(), r);
    for (const auto& [name, k] : params.instance.sma_kernel_by_class)
      std::printf("  SMA kernel of %s: %d%s\n", name.c_str(), k, k == 0 ? " (no attention)" : "");
    if (sim_scans > 0) {
#ifdef PCL_SMAC_HAVE_SIM
      sim::SimulatorParams sp;
      sp.sensor = sim_sensor.empty() ? info.sensor : SensorParams::fromNameOrFile(sim_sensor);
      sp.scene = tools::sceneFromOption(scene_path);
      sp.deskew = !sp.sensor.lasers.empty();  // a fitted sensor: simulated like SemanticKITTI's scans
      const sim::Simulator simulator(sp);
      PanopticEvaluator evaluator(classes);
      double net_ms = 0, post_ms = 0;
      tools::ProgressBar bar("simulated scans", static_cast<std::size_t>(sim_scans), "scan");
      for (int i = 0; i < sim_scans; ++i) {
        const auto scan = simulator.scan(seed0 + static_cast<unsigned long long>(i));
        const PanopticResult r = pipeline.segment(scan.cloud);
        net_ms += r.network_ms;
        post_ms += r.instance_ms + r.labelling_ms;
        evaluator.addScan(r.labels, scan.labels, "prediction", "simulated scan seed " + std::to_string(seed0 + i));
        bar.advance();
      }
      bar.finish();
      print(("simulated (seeds " + std::to_string(seed0) + "..)").c_str(), evaluator.results());
      if (confusion) printConfusion(classes, evaluator);
      std::printf("  mean network %.1f ms, post-network %.1f ms per scan\n", net_ms / sim_scans, post_ms / sim_scans);
#else
      throw Error("this build has no simulator (pcl_smac_sim)");
#endif
    }
    if (!kitti.empty()) {
      PanopticEvaluator pooled(classes);
      for (const std::string& root : kitti) {
        PanopticEvaluator evaluator(classes);
        std::size_t found = 0;
        for (const ScanFile& f : listScanFiles(root)) {
          if (f.labels.empty()) continue;
          ++found;
          Cloud cloud;
          readCloud(f.scan, cloud);
          const auto gt = readLabels(f.labels, static_cast<long long>(cloud.size()));
          const auto labels = pipeline.segment(cloud).labels;
          evaluator.addScan(labels, gt, "prediction", f.labels);
          pooled.addScan(labels, gt, "prediction", f.labels);
        }
        if (found == 0) throw fileError(root, "holds no labelled scans");
        print(("real " + root).c_str(), evaluator.results());
        if (confusion) printConfusion(classes, evaluator);
      }
      if (kitti.size() > 1) print("real, pooled", pooled.results());
      if (kitti.size() > 1 && confusion) printConfusion(classes, pooled);
    }
    return 0;
  });
}
