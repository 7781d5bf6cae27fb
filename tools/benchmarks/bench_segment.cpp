// The user's path: pcl::SMACPanopticSegmentation<PointXYZI>::segment() itself, with the shipped
// model, on the first real SemanticKITTI frame (../shared/data/semantickitti/sequences/00/
// velodyne/000000.bin, 124,668 points) when present, else the bundled data/samples/sim_hdl64.bin.
// One warm-up call, then --runs calls; the stage timings of every call come from
// getLastResult() and the table gives their medians, with the wall and process CPU time of the
// whole segment() call.
//   segment               the facade as a user builds it (model file, setNumberOfThreads).
//   segment/vs_reference  the same facade and one whose backend runs the network without the
//                         inference optimisations (NetBackend::InferenceOptions::reference()),
//                         called alternately within each iteration so that both see the same
//                         machine load; ratios per stage, and whether the labels are identical.
// Options: --runs=N (default 11), --threads=N (setNumberOfThreads; default 0 = all cores),
// --model=PATH (default the shipped data/models/default.smac), --scan=PATH (.bin).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench_support.h"
#include "pcl_smac/core/io/data_paths.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/core/class_config.h"
#include "pcl_smac/net/net_backend.h"
#include "pcl_smac/smac_panoptic_segmentation.h"

using namespace pcl_smac;

namespace {
using Clock = std::chrono::steady_clock;
using bench_support::median;
using Segmentation = pcl::SMACPanopticSegmentation<pcl::PointXYZI>;

int g_runs = 11;
int g_threads = 0;
std::string g_model, g_scan;

std::string scanPath() {
  if (!g_scan.empty()) return g_scan;
  const std::string real = std::string(PCL_SMAC_SHARED_DATA) + "/semantickitti/sequences/00/velodyne/000000.bin";
  return std::filesystem::exists(real) ? real : dataFile("samples/sim_hdl64.bin");
}

std::string modelPath() { return g_model.empty() ? dataFile("models/default.smac") : g_model; }

const Cloud::ConstPtr& scan() {
  static const Cloud::ConstPtr cloud = [] {
    Cloud::Ptr c(new Cloud);
    readBin(scanPath(), *c);
    return c;
  }();
  return cloud;
}

/// Per-call samples of one configuration of the facade (ms).
struct Samples {
  std::map<std::string, std::vector<double>> ms;
  void add(const Segmentation& seg, double wall, double cpu) {
    const PanopticResult& r = seg.getLastResult();
    ms["projection"].push_back(r.projection_ms);
    ms["network"].push_back(r.network_ms);
    ms["instances"].push_back(r.instance_ms);
    ms["labelling"].push_back(r.labelling_ms);
    ms["post_network"].push_back(r.instance_ms + r.labelling_ms);
    ms["stages_total"].push_back(r.totalMs());
    ms["segment_wall"].push_back(wall);
    ms["segment_cpu"].push_back(cpu);
  }
  double m(const std::string& key) const { return median(ms.at(key)); }
};
const std::vector<std::string> kKeys{"projection", "network",      "instances",    "labelling",
                                     "post_network", "stages_total", "segment_wall", "segment_cpu"};

std::map<std::string, Samples> g_samples;  // configuration -> samples
bool g_same_labels = true;

/// One timed segment() call; returns the labels.
std::vector<std::uint32_t> timedSegment(Segmentation& seg, Samples& s) {
  pcl::PointCloud<pcl::PointXYZL> out;
  const auto t0 = Clock::now();
  const double c0 = bench_support::processCpuMs();
  seg.segment(out);
  const double cpu = bench_support::processCpuMs() - c0;
  const double wall = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  if (out.size() != scan()->size()) throw Error("segment() failed (see PCL_ERROR above)");
  s.add(seg, wall, cpu);
  return labelsOf(out);
}

std::unique_ptr<Segmentation> makeFacade() {
  auto seg = std::make_unique<Segmentation>();
  seg->setModelFile(modelPath());
  seg->setNumberOfThreads(static_cast<unsigned>(g_threads));
  seg->setInputCloud(scan());
  return seg;
}

void setCounters(benchmark::State& state, const Samples& s) {
  for (const auto& key : kKeys) state.counters[key + "_ms"] = s.m(key);
  state.counters["points"] = static_cast<double>(scan()->size());
}

void BM_Segment(benchmark::State& state) {
  auto seg = makeFacade();
  Samples warm_up;
  timedSegment(*seg, warm_up);
  Samples& s = g_samples["segment"];
  for (auto _ : state) {
    timedSegment(*seg, s);
    state.SetIterationTime(s.ms["segment_wall"].back() / 1000.0);
  }
  setCounters(state, s);
}

void BM_SegmentVsReference(benchmark::State& state) {
  auto fast = makeFacade();
  auto reference = makeFacade();
  const int classes = ClassConfig::loadDefault().numClasses();
  reference->setSemanticBackend(std::make_shared<net::NetBackend>(
      net::readModel(modelPath(), classes), "reference", net::NetBackend::InferenceOptions::reference()));
  Samples warm_up;
  timedSegment(*fast, warm_up);
  timedSegment(*reference, warm_up);
  Samples& f = g_samples["fast"];
  Samples& r = g_samples["reference"];
  for (auto _ : state) {
    const auto a = timedSegment(*reference, r);
    const auto b = timedSegment(*fast, f);
    g_same_labels = g_same_labels && a == b;
    state.SetIterationTime(f.ms["segment_wall"].back() / 1000.0);
  }
  setCounters(state, f);
  state.counters["same_labels"] = g_same_labels ? 1 : 0;
}

void printTables() {
  std::printf("\n## segment(), %s (%zu points), %s, setNumberOfThreads(%d), median of %d calls after one warm-up "
              "(ms)\n\n| configuration |",
              scanPath().c_str(), scan()->size(), modelPath().c_str(), g_threads, g_runs);
  for (const auto& key : kKeys) std::printf(" %s |", key.c_str());
  std::printf("\n|---|");
  for (std::size_t i = 0; i < kKeys.size(); ++i) std::printf("---:|");
  std::printf("\n");
  for (const auto& [name, s] : g_samples) {
    std::printf("| %s |", name.c_str());
    for (const auto& key : kKeys) std::printf(" %.1f |", s.m(key));
    std::printf("\n");
  }
  if (g_samples.count("fast") && g_samples.count("reference")) {
    std::printf("\nreference / fast, ratio of medians (same process, alternating calls):");
    for (const auto& key : kKeys) {
      const double fast = g_samples["fast"].m(key);
      std::printf(" %s %.2fx;", key.c_str(), fast > 0 ? g_samples["reference"].m(key) / fast : 0.0);
    }
    std::printf(" labels identical in every call: %s\n", g_same_labels ? "yes" : "NO");
  }
}

}  // namespace

int main(int argc, char** argv) {
  bench_support::Flags flags;
  flags.int_flag("--runs=", &g_runs, 1);
  flags.int_flag("--threads=", &g_threads, 0);
  flags.string_flag("--model=", &g_model);
  flags.string_flag("--scan=", &g_scan);
  std::vector<char*> args = flags.take(argc, argv);
  try {
    scan();
    benchmark::RegisterBenchmark("segment", BM_Segment)
        ->Iterations(g_runs)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("segment/vs_reference", BM_SegmentVsReference)
        ->Iterations(g_runs)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond);
    if (bench_support::runBenchmarks(args) != 0) return 2;
    printTables();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_segment: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
