// Scans per second of the panoptic evaluator on ~123k-point scans: the real SemanticKITTI
// frames of ../shared/data when present (else seeded synthetic scans of 123k points with
// 14 cars and 12 stuff regions), against predictions made from them with 10 % of the
// points relabelled at random. Items per second = scans per second.
//  - BM_AddScan: in memory, one thread; BM_AddScanThreads: one evaluator per thread.
//  - BM_ReadAndAddScan: both .label files read from disk (page cache) as well, as the
//    reference script does.
//  - BM_ReferenceTranscription: the in-process baseline, a plain C++ transcription of the
//    reference's algorithm (tests/support/reference_panoptic_eval.h: one masked pass per
//    class, std::map for np.unique). The Python reference itself cannot run here (no numpy).
// Run: build/tools/benchmarks/bench_evaluator --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <filesystem>
#include <random>
#include <thread>

#include <benchmark/benchmark.h>

#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/eval/panoptic_evaluator.h"
#include "support/reference_panoptic_eval.h"

using namespace pcl_smac;

namespace {

const ClassConfig& config() {
  static const ClassConfig c = ClassConfig::loadDefault();
  return c;
}

std::vector<std::uint32_t> syntheticScan(unsigned seed) {
  std::mt19937 rng(seed);
  const std::uint32_t stuff[] = {40, 44, 48, 50, 51, 60, 70, 71, 72, 80, 81, 0};
  std::vector<std::uint32_t> l;
  l.reserve(123000);
  std::uniform_int_distribution<int> run(200, 4000), car(30, 1500);
  while (l.size() < 123000 - 20000) l.insert(l.end(), run(rng), stuff[rng() % 12]);
  for (std::uint32_t c = 0; c < 14; ++c) l.insert(l.end(), car(rng), encodePanoptic(10, 200 + c));
  l.resize(123000, 70);
  return l;
}

std::vector<std::uint32_t> noisyPrediction(const std::vector<std::uint32_t>& gt, unsigned seed) {
  std::vector<std::uint32_t> raw_ids;
  for (const auto& kv : config().learningMap()) raw_ids.push_back(kv.first);
  std::mt19937 rng(seed);
  std::bernoulli_distribution flip(0.1);
  std::vector<std::uint32_t> pred = gt;
  for (auto& p : pred)
    if (flip(rng)) p = encodePanoptic(raw_ids[rng() % raw_ids.size()], rng() % 4);
  return pred;
}

struct Pair {
  std::vector<std::uint32_t> gt, pred;
  std::string gt_path, pred_path;
};

// The scan pairs, also written to a temporary directory for the read benchmark.
const std::vector<Pair>& pairs() {
  static const std::vector<Pair> all = [] {
    std::vector<Pair> out;
    const std::string dir = std::string(PCL_SMAC_SHARED_DATA) + "/semantickitti/sequences/00/labels/";
    const auto tmp = std::filesystem::temp_directory_path() / ("bench_evaluator_" + std::to_string(::getpid()));
    std::filesystem::create_directories(tmp);
    for (unsigned k = 0; k < 3; ++k) {
      Pair p;
      const std::string real = dir + "00000" + std::to_string(k) + ".label";
      p.gt = std::filesystem::exists(real) ? readLabels(real) : syntheticScan(k + 1);
      p.pred = noisyPrediction(p.gt, 100 + k);
      p.gt_path = (tmp / ("gt" + std::to_string(k) + ".label")).string();
      p.pred_path = (tmp / ("pred" + std::to_string(k) + ".label")).string();
      writeLabels(p.gt_path, p.gt);
      writeLabels(p.pred_path, p.pred);
      out.push_back(std::move(p));
    }
    return out;
  }();
  return all;
}

void removeTemporaries() {
  if (pairs().empty()) return;
  std::error_code ec;
  std::filesystem::remove_all(std::filesystem::path(pairs()[0].gt_path).parent_path(), ec);
}

void setCounters(benchmark::State& state) {
  state.SetItemsProcessed(state.iterations());
  state.counters["points_per_scan"] =
      benchmark::Counter(static_cast<double>(pairs()[0].gt.size()), benchmark::Counter::kAvgThreads);
}

// In-memory addScan over the pairs, starting at this benchmark thread's pair; one
// evaluator per benchmark thread (merged in real use). BM_AddScan reports CPU time,
// BM_AddScanThreads wall time over 1 and all threads.
void addScans(benchmark::State& state) {
  PanopticEvaluator ev(config());
  std::size_t k = static_cast<std::size_t>(state.thread_index());
  for (auto _ : state) {
    const Pair& p = pairs()[k++ % pairs().size()];
    ev.addScan(p.pred, p.gt);
  }
  benchmark::DoNotOptimize(ev.results().pq);
  setCounters(state);
}

void BM_AddScan(benchmark::State& state) { addScans(state); }
void BM_AddScanThreads(benchmark::State& state) { addScans(state); }

void BM_ReadAndAddScan(benchmark::State& state) {
  PanopticEvaluator ev(config());
  std::vector<std::uint32_t> gt, pred;  // reused, as smac_evaluate's workers do
  std::size_t k = static_cast<std::size_t>(state.thread_index());
  for (auto _ : state) {
    const Pair& p = pairs()[k++ % pairs().size()];
    readLabels(p.gt_path, gt);
    readLabels(p.pred_path, pred);
    ev.addScan(pred, gt, p.pred_path, p.gt_path);
  }
  benchmark::DoNotOptimize(ev.results().pq);
  setCounters(state);
}

void BM_ReferenceTranscription(benchmark::State& state) {
  pcl_smac_test::ReferencePanopticEval ref(config(), 50);
  std::size_t k = 0;
  for (auto _ : state) {
    const Pair& p = pairs()[k++ % pairs().size()];
    ref.addLabels(p.pred, p.gt);
  }
  benchmark::DoNotOptimize(ref.scores().pq_mean);
  setCounters(state);
}

const int kAllThreads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

}  // namespace

BENCHMARK(BM_AddScan)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AddScanThreads)->Threads(1)->Threads(kAllThreads)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadAndAddScan)->Threads(1)->Threads(kAllThreads)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReferenceTranscription)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  pairs();  // build the inputs before any timing
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  removeTemporaries();
  return 0;
}
