// The instance backends side by side (the paper's Table III ablation): on the same
// simulated HDL-64E scans (seeds 2000000000.., the held-out test seeds of smac_score_model,
// which training never draws; --first-seed=N to change; pcl_smac::sim::Simulator), the instance step's
// time per scan and PQ-things of the whole pipeline, per backend and per semantics source:
//   gt        ground-truth classes and offsets (GroundTruthOracleBackend)
//   gt-noisy  ground-truth classes, offsets + N(0, 0.3 m) per axis
//   gt-raw    ground-truth classes, zero offsets (clustering the raw points)
//   model     the network (--model=FILE.smac, default: the shipped model; skipped when
//             there is none)
// Only the instance step (clusterForeground) is timed; projection, network and labelling
// run untimed around it. Each scan's prediction (classes and foreground) is computed once
// per semantics source and shared by the five backends, so the network runs once per scan.
// "smac" and "bfs" use one BFS radius (0.75 m) for every class and "smac" one SMA kernel (7),
// as the paper; "smac+radii" and "bfs+radii" the pipeline's per-class radii
// (InstanceParams::defaultBfsRadiusByClass) and, for smac, its per-class SMA kernels
// (defaultSmaKernelByClass): the pipeline's defaults.
// One benchmark iteration = one scan; --scans=N (default 100).
// After the runs a markdown table gives the median wall and thread-CPU time per scan, the
// ratio to SMAC on the same semantics (--threads=N limits TBB), and PQ-things (the
// reference mean over the 8 thing classes) and PQ over the thing classes present in the
// ground truth.
// --figures=DIR writes one figure per semantics source and backend (DIR/<semantics>_<backend>.png
// and its key as _key.csv): the first scan, prediction next to the ground truth with the
// wrongly classified points, instance outlines with ids.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <exception>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <time.h>

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "bench_support.h"
#include "pcl_smac/core/eval/panoptic_evaluator.h"
#include "pcl_smac/core/eval/panoptic_figure.h"
#include "pcl_smac/core/pipeline/oracle_backend.h"
#include "pcl_smac/core/pipeline/panoptic_pipeline.h"
#include "pcl_smac/core/pipeline/voting.h"
#include "pcl_smac/facade_support.h"
#include "pcl_smac/sim/simulator.h"

using namespace pcl_smac;

namespace {
using bench_support::median;
using bench_support::threadCpuSeconds;

int g_scans = 100;
int g_first_seed = 2000000000;  // --first-seed=N; the default is smac_score_model's test seeds
std::string g_model_path;  // --model=FILE; "" = the shipped model
std::string g_figures_dir;  // --figures=DIR; "" = no figures

struct Scan {
  Cloud cloud;
  std::vector<std::uint32_t> labels;
};

const std::vector<Scan>& scans() {
  static const std::vector<Scan> all = [] {
    std::vector<Scan> v(static_cast<std::size_t>(g_scans));
    const sim::Simulator simulator;
    for (int i = 0; i < g_scans; ++i) {
      sim::SimulatedScan s = simulator.scan(static_cast<std::uint64_t>(g_first_seed) + static_cast<std::uint64_t>(i));
      v[i].cloud = std::move(s.cloud);
      v[i].labels = std::move(s.labels);
    }
    return v;
  }();
  return all;
}

const ClassConfig& classes() {
  static const ClassConfig c = ClassConfig::loadDefault();
  return c;
}

std::string modelPath() { return g_model_path.empty() ? defaultModelPath() : g_model_path; }

std::shared_ptr<SemanticBackend> shippedModel() {
  static const std::shared_ptr<SemanticBackend> model = []() -> std::shared_ptr<SemanticBackend> {
    const std::string path = modelPath();
    if (path.empty()) return nullptr;
    try {
      return loadModelBackend(path);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_backends: %s\n", e.what());
      return nullptr;
    }
  }();
  return model;
}

std::shared_ptr<SemanticBackend> semanticsFor(const std::string& mode, const Scan& scan, std::size_t index) {
  if (mode == "model") return shippedModel();
  GroundTruthOracleBackend::Options o;
  o.offsets = mode != "gt-raw";
  o.offset_noise_std = mode == "gt-noisy" ? 0.3f : 0.0f;
  o.seed = static_cast<unsigned>(index + 1);
  return std::make_shared<GroundTruthOracleBackend>(scan.cloud, scan.labels, classes(), SensorParams::hdl64(), o);
}

// What the instance step and the labelling need from one scan's prediction.
struct Prepared {
  std::vector<int> semantic;  // per pixel
  Foreground fg;
};

// The prediction of `mode` on scan `index`, computed at the first call and kept, so every
// backend clusters the same foreground and the network runs once per scan.
const Prepared& prepared(const std::string& mode, const Scan& scan, std::size_t index, const RangeImage& image) {
  static std::map<std::pair<std::string, std::size_t>, Prepared> cache;
  auto it = cache.find({mode, index});
  if (it == cache.end()) {
    PixelPrediction pred = semanticsFor(mode, scan, index)->predict(image);
    Prepared p;
    p.fg = selectForeground(image, pred, classes());
    p.semantic = std::move(pred.semantic);
    it = cache.emplace(std::make_pair(mode, index), std::move(p)).first;
  }
  return it->second;
}

// Back to the points on one scan: pixel lookup (the baseline), KNN for the points that
// lost their pixel (the default), and RangeNet++'s KNN for every point.
void BM_ToPoints(benchmark::State& state) {
  const Scan& scan = scans()[0];
  const RangeImage image = RangeProjection(SensorParams::hdl64()).project(scan.cloud);
  const PixelPrediction pred = semanticsFor("gt", scan, 0)->predict(image);
  const Foreground fg = selectForeground(image, pred, classes());
  const auto pixel_instance = instancesToPixels(image, fg, clusterForeground(SmacBackend(SmacParams()), fg.points, {}, false));
  const int mode = static_cast<int>(state.range(0));
  for (auto _ : state)
    benchmark::DoNotOptimize(labelPoints(image, scan.cloud, pred.semantic, pixel_instance, mode > 0, KnnParams(), mode == 1));
  state.SetLabel(mode == 0 ? "pixel lookup" : mode == 1 ? "knn lost points" : "knn every point");
}

struct Row {
  std::vector<double> per_scan_ms;      // wall time, every repetition's scans
  std::vector<double> per_scan_cpu_ms;  // CPU time of the calling thread (the backends are single-threaded)
  double pq_things = 0, pq_present = 0, fg_points = 0, instances = 0;
  std::vector<std::uint32_t> first_scan_labels;  // the labels of scans()[0], for the figure
};
std::map<std::pair<std::string, std::string>, Row> g_rows;  // (mode, backend)

void BM_Instances(benchmark::State& state, const std::string& backend_name, const std::string& mode) {
  if (mode == "model" && !shippedModel()) {
    state.SkipWithError("no shipped model (data/models/*.smac) or no network library");
    return;
  }
  // "smac", "bfs": one radius (0.75 m) for every class, as the paper; "smac+radii",
  // "bfs+radii": the pipeline's default per-class radii.
  PanopticParams params;
  const std::string suffix = "+radii";
  const bool per_class_radii =
      backend_name.size() > suffix.size() && backend_name.compare(backend_name.size() - suffix.size(), suffix.size(), suffix) == 0;
  params.instance.backend = per_class_radii ? backend_name.substr(0, backend_name.size() - suffix.size()) : backend_name;
  if (!per_class_radii) params.instance.bfs_radius_by_class.clear(), params.instance.sma_kernel_by_class.clear();
  const std::unique_ptr<InstanceBackend> backend = makeInstanceBackend(params.instance, classes());
  const RangeProjection projection(SensorParams::hdl64());
  PanopticEvaluator eval(classes());
  Row& row = g_rows[{mode, backend_name}];
  double fg_total = 0, inst_total = 0;
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t index = i % scans().size();
    const Scan& scan = scans()[index];
    const RangeImage image = projection.project(scan.cloud);
    const Prepared& pre = prepared(mode, scan, index, image);
    const Foreground& fg = pre.fg;
    // The oracle has no SMA head; the network's attention MLP runs inside the timed step.
    const std::shared_ptr<SemanticBackend> semantics = mode == "model" ? shippedModel() : nullptr;
    SmaAttention attention;
    if (semantics && semantics->hasSmaHead())
      attention = [&](const std::vector<float>& f, std::size_t n) { return semantics->smaAttentionLogits(f, n); };
    const double c0 = threadCpuSeconds();
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<std::uint32_t> ids = clusterForeground(*backend, fg.points, attention, false);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu = threadCpuSeconds() - c0;
    state.SetIterationTime(seconds);
    row.per_scan_ms.push_back(seconds * 1e3);
    row.per_scan_cpu_ms.push_back(cpu * 1e3);
    PointLabels points = labelPoints(image, scan.cloud, pre.semantic, instancesToPixels(image, fg, ids),
                                     params.use_knn, params.knn, params.knn_lost_points_only);
    inst_total += static_cast<double>(removeSmallInstances(points.instance, params.min_points_per_instance));
    majorityVote(points.semantic, points.instance);
    std::vector<std::uint32_t> labels = encodeLabels(points, classes());
    eval.addScan(labels, scan.labels);
    if (index == 0) row.first_scan_labels = std::move(labels);
    fg_total += static_cast<double>(fg.points.size());
    ++i;
  }
  const PanopticResults res = eval.results();
  double present_sum = 0;
  int present = 0;
  for (const ClassScores& c : res.classes)
    if (c.is_thing && c.sem_tp + c.sem_fn > 0) {  // the class has ground-truth points
      present_sum += c.pq;
      ++present;
    }
  row.pq_things = res.pq_things;
  row.pq_present = present > 0 ? present_sum / present : 0.0;
  row.fg_points = fg_total / static_cast<double>(i);
  row.instances = inst_total / static_cast<double>(i);
  state.counters["PQ_th"] = row.pq_things;
  state.counters["PQ_th_present"] = row.pq_present;
  state.counters["fg_points"] = row.fg_points;
  state.counters["instances"] = row.instances;
}

// The whole post-network step (foreground, SMAC, back to the points, voting, labels) of
// the default pipeline on the same scans, ground-truth semantics.
void BM_PostNetwork(benchmark::State& state) {
  const PanopticParams params;
  const auto backend = makeInstanceBackend(params.instance, classes());
  const RangeProjection projection(SensorParams::hdl64());
  std::vector<double> foreground_ms, cluster_ms, label_ms, vote_ms;
  std::size_t i = 0;
  for (auto _ : state) {
    const Scan& scan = scans()[i % scans().size()];
    const auto semantics = semanticsFor("gt", scan, i);
    const RangeImage image = projection.project(scan.cloud);
    const PixelPrediction pred = semantics->predict(image);
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    const Foreground fg = selectForeground(image, pred, classes());
    const auto t1 = Clock::now();
    const auto ids = clusterForeground(*backend, fg.points, {}, false);
    const auto t2 = Clock::now();
    PointLabels points = labelPoints(image, scan.cloud, pred.semantic, instancesToPixels(image, fg, ids),
                                     params.use_knn, params.knn, params.knn_lost_points_only);
    const auto t3 = Clock::now();
    removeSmallInstances(points.instance, params.min_points_per_instance);
    majorityVote(points.semantic, points.instance);
    benchmark::DoNotOptimize(encodeLabels(points, classes()));
    const auto t4 = Clock::now();
    auto ms = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
    foreground_ms.push_back(ms(t0, t1));
    cluster_ms.push_back(ms(t1, t2));
    label_ms.push_back(ms(t2, t3));
    vote_ms.push_back(ms(t3, t4));
    state.SetIterationTime(std::chrono::duration<double>(t4 - t0).count());
    ++i;
  }
  state.counters["points"] = static_cast<double>(scans()[0].cloud.size());
  state.counters["lost_points"] = static_cast<double>(projection.project(scans()[0].cloud).lost_points.size());
  state.counters["foreground_ms"] = median(foreground_ms);
  state.counters["smac_ms"] = median(cluster_ms);
  state.counters["to_points_ms"] = median(label_ms);
  state.counters["voting_ms"] = median(vote_ms);
}

void printTable() {
  if (g_rows.count({"model", "smac"})) std::printf("\nmodel: %s\n", modelPath().c_str());
  std::printf("\n| semantics | backend | median ms/scan | x SMAC | median CPU ms/scan | x SMAC (CPU) | PQ-things | "
              "PQ (things present) | fg pixels | instances |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const auto& [key, row] : g_rows) {
    if (row.per_scan_ms.empty()) continue;
    const auto smac = g_rows.find({key.first, "smac"});
    const bool has_base = smac != g_rows.end() && !smac->second.per_scan_ms.empty();
    const double base = has_base ? median(smac->second.per_scan_ms) : 0.0;
    const double base_cpu = has_base ? median(smac->second.per_scan_cpu_ms) : 0.0;
    const double t = median(row.per_scan_ms), cpu = median(row.per_scan_cpu_ms);
    std::printf("| %s | %s | %.2f | %.1f | %.2f | %.1f | %.4f | %.4f | %.0f | %.1f |\n", key.first.c_str(),
                key.second.c_str(), t, base > 0 ? t / base : 0.0, cpu, base_cpu > 0 ? cpu / base_cpu : 0.0,
                row.pq_things, row.pq_present, row.fg_points, row.instances);
  }
}

// One figure per row of the table: the first scan, prediction | truth | wrong class.
void writeFigures() {
  if (g_figures_dir.empty()) return;
  const Scan& scan = scans()[0];
  const RangeImage image = RangeProjection(SensorParams::hdl64()).project(scan.cloud);
  for (const auto& [key, row] : g_rows) {
    if (row.first_scan_labels.size() != scan.cloud.size()) continue;
    PanopticFigureOptions o;
    o.title = "bench_backends: backend " + key.second + ", semantics " + key.first + ", scan seed " +
              std::to_string(g_first_seed);
    char buf[200];
    std::snprintf(buf, sizeof buf, "over %d scans: PQ-things %.4f, instance step median %.2f ms wall, %.2f ms CPU per scan",
                  g_scans, row.pq_things, median(row.per_scan_ms), median(row.per_scan_cpu_ms));
    o.subtitle = buf;
    o.instance_outlines = true;
    const std::string base = g_figures_dir + "/" + key.first + "_" + key.second;
    writePanopticFigure(renderPanopticFigure(scan.cloud, row.first_scan_labels, image, classes(), o, scan.labels),
                        base + ".png", base + "_key.csv");
    std::printf("wrote %s.png\n", base.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  int threads = 0;
  bench_support::Flags flags;
  flags.int_flag("--scans=", &g_scans, 1);
  flags.int_flag("--first-seed=", &g_first_seed, 0);
  flags.int_flag("--threads=", &threads, 1);
  flags.string_flag("--model=", &g_model_path);
  flags.string_flag("--figures=", &g_figures_dir);
  std::vector<char*> args = flags.take(argc, argv);
  // --threads=N limits TBB (KNN, simulator) to N threads; default: all cores.
  std::unique_ptr<tbb::global_control> limit;
  if (threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);
  int n = static_cast<int>(args.size());
  std::vector<std::string> variants = instanceBackendNames();
  variants.insert(variants.begin() + 2, {"smac+radii", "bfs+radii"});
  for (const std::string mode : {"gt", "gt-noisy", "gt-raw", "model"})
    for (const std::string& backend : variants)
      benchmark::RegisterBenchmark(("instances/" + mode + "/" + backend).c_str(), BM_Instances, backend, mode)
          ->Iterations(g_scans)
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("to_points", BM_ToPoints)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("post_network/gt/smac", BM_PostNetwork)
      ->Iterations(g_scans)
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond);
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  printTable();
  try {
    writeFigures();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_backends: %s\n", e.what());
    return 1;
  }
  return 0;
}
