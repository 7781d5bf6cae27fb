// One training step of smac_train, phase by phase, on crops of the bundled simulated scan
// (data/samples/sim_hdl64.bin + .label): what a step of `smac_train` spends its time on.
//   step/<preset>   one iteration = one step as Trainer::trainStep runs it (batch building,
//                   forward, the six losses, backward, gradient clipping, SGD), each phase
//                   timed (wall and process CPU) through computeLosses' phase observer.
//   ops/<preset>    one iteration = one step under LibTorch's (legacy) profiler; after the
//                   runs, the operators with the largest self CPU time, summed over the
//                   iterations' threads, as a share of the step.
// Tables of medians after the runs. Options: --runs=N (default 11), --threads=N (default 2),
// --batch=N (2), --crop=W (512), --top=N (operators listed, 25), --scan=PATH (.bin with a
// .label next to it), --clsa-layers=N (override the presets' CLSA layers, e.g. 0 to see
// what the CLSA convolution costs a step).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <torch/csrc/autograd/profiler_legacy.h>
#include <torch/torch.h>

#include "bench_support.h"
#include "pcl_smac/core/io/data_paths.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/range/range_projection.h"
#include "pcl_smac/net/losses.h"
#include "pcl_smac/net/smac_net.h"
#include "pcl_smac/net/training_data.h"
#include "pcl_smac/net/training_step.h"

using namespace pcl_smac;
using namespace pcl_smac::net;

namespace {
using Clock = std::chrono::steady_clock;

int g_runs = 11, g_threads = 2, g_batch = 2, g_crop = 512, g_top = 25, g_clsa_layers = -1;
std::string g_scan;

using bench_support::median;
double cpuMs() { return bench_support::processCpuMs(); }

const ClassConfig& classes() {
  static const ClassConfig c = ClassConfig::loadDefault();
  return c;
}

const LabeledScan& scan() {
  static const LabeledScan s = [] {
    LabeledScan l;
    const std::string bin = g_scan.empty() ? dataFile("samples/sim_hdl64.bin") : g_scan;
    readBin(bin, l.cloud);
    const bool dot_bin = bin.size() >= 4 && bin.compare(bin.size() - 4, 4, ".bin") == 0;
    const std::string label = bin.substr(0, bin.size() - (dot_bin ? 4 : 0)) + ".label";
    readLabels(label, l.labels, l.cloud.size());
    return l;
  }();
  return s;
}

/// Everything a step needs, built as Trainer builds it (cpu or paper preset, SGD with the
/// paper's momentum and weight decay, the class weights of the YAML).
struct Setup {
  SmacNet net{nullptr};
  std::unique_ptr<torch::optim::SGD> optimizer;
  torch::Tensor class_weights;
  RangeProjection projection{SensorParams::hdl64()};
  LossWeights loss;
  SmaParams sma;
  AugmentParams augment;
  std::mt19937_64 rng{1};

  explicit Setup(const std::string& preset) {
    NetConfig config = NetConfig::preset(preset);
    if (g_clsa_layers >= 0) config.clsa_layers = g_clsa_layers;
    config.num_classes = classes().numClasses();
    torch::manual_seed(1);
    net = SmacNet(config);
    net->train();
    for (auto& p : net->parameters()) p.mutable_grad() = torch::zeros_like(p);
    optimizer = std::make_unique<torch::optim::SGD>(
        net->parameters(), torch::optim::SGDOptions(0.01).momentum(0.9).weight_decay(1e-5));
    class_weights = torch::tensor(classWeightsFromFrequencies(classes().trainFrequencies(), classes().ignoredIds()),
                                  torch::kFloat);
  }

  Batch batch() {
    std::vector<TrainingExample> examples;
    for (int b = 0; b < g_batch; ++b) {
      const LabeledScan s = net::augment(scan(), augment, rng);
      TrainingExample ex = makeExample(projection.project(s.cloud), s, classes());
      if (g_crop > 0 && g_crop < ex.width) ex = cropColumns(ex, chooseCropColumn(ex, g_crop, 0.5, rng), g_crop);
      examples.push_back(std::move(ex));
    }
    return collate(examples);
  }
};

const std::vector<std::string> kPhases{"batch", "forward", "wce", "lovasz", "tv", "offset", "sma", "repel_attract",
                                       "backward", "clip_and_sgd", "step"};

/// One training step, each phase recorded into `wall` / `cpu` (ms).
void timedStep(Setup& s, std::map<std::string, double>& wall, std::map<std::string, double>& cpu) {
  auto t = Clock::now();
  double c = cpuMs();
  const auto t_step = t;
  const double c_step = c;
  const auto lap = [&](const char* phase) {
    const auto now = Clock::now();
    const double cnow = cpuMs();
    wall[phase] = std::chrono::duration<double, std::milli>(now - t).count();
    cpu[phase] = cnow - c;
    t = now;
    c = cnow;
  };
  const Batch batch = s.batch();
  lap("batch");
  const LossTerms losses = computeLosses(s.net, batch, s.class_weights, s.loss, s.sma, lap);
  s.optimizer->zero_grad();
  losses.total.backward();
  lap("backward");
  torch::nn::utils::clip_grad_norm_(s.net->parameters(), 10.0);
  s.optimizer->step();
  lap("clip_and_sgd");
  wall["step"] = std::chrono::duration<double, std::milli>(Clock::now() - t_step).count();
  cpu["step"] = cpuMs() - c_step;
}

struct StepRow {
  std::map<std::string, std::vector<double>> wall, cpu;
  int64_t params = 0;
};
std::map<std::string, StepRow> g_steps;

void BM_Step(benchmark::State& state, const std::string& preset) {
  Setup s(preset);
  {  // one step outside the timing: first-call allocations and oneDNN kernel generation
    std::map<std::string, double> w, c;
    timedStep(s, w, c);
  }
  StepRow& row = g_steps[preset];
  row.params = parameterCount(*s.net);
  for (auto _ : state) {
    std::map<std::string, double> w, c;
    timedStep(s, w, c);
    for (const auto& [k, v] : w) row.wall[k].push_back(v);
    for (const auto& [k, v] : c) row.cpu[k].push_back(v);
    state.SetIterationTime(w["step"] / 1e3);
  }
}

// ---------------------------------------------------------------------------------------
// Operator self times from the legacy profiler's push/pop events, per thread.
struct OpTotals {
  std::map<std::string, double> self_us;
  std::map<std::string, int64_t> calls;
  double step_us = 0;  // sum over the profiled steps of the step's wall time
};
std::map<std::string, OpTotals> g_ops;

void addSelfTimes(const torch::autograd::profiler::thread_event_lists& lists, OpTotals& totals) {
  using torch::autograd::profiler::EventKind;
  using torch::autograd::profiler::LegacyEvent;
  for (const auto& events : lists) {
    struct Open {
      const LegacyEvent* event;
      double child_us;
    };
    std::vector<Open> stack;
    for (const auto& e : events) {
      if (e.kind() == EventKind::PushRange) {
        stack.push_back({&e, 0.0});
      } else if (e.kind() == EventKind::PopRange && !stack.empty()) {
        const Open open = stack.back();
        stack.pop_back();
        const double total = open.event->cpuElapsedUs(e);
        totals.self_us[open.event->name()] += std::max(0.0, total - open.child_us);
        ++totals.calls[open.event->name()];
        if (!stack.empty()) stack.back().child_us += total;
      }
    }
  }
}

void BM_Ops(benchmark::State& state, const std::string& preset) {
  Setup s(preset);
  std::map<std::string, double> w, c;
  timedStep(s, w, c);
  OpTotals& totals = g_ops[preset];
  for (auto _ : state) {
    const auto t0 = Clock::now();
    {
      torch::autograd::profiler::TLSLegacyProfilerGuard guard(
          torch::profiler::impl::ProfilerConfig(torch::profiler::impl::ProfilerState::CPU),
          [&totals](const torch::autograd::profiler::thread_event_lists& lists) { addSelfTimes(lists, totals); });
      timedStep(s, w, c);
    }
    const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    totals.step_us += us;
    state.SetIterationTime(us / 1e6);
  }
}

void printTables() {
  if (!g_steps.empty()) {
    std::printf("\n## One training step (batch %d x 64 x %d, %d threads), median ms over %d runs\n\n", g_batch,
                g_crop, g_threads, g_runs);
    std::printf("| phase |");
    for (const auto& [preset, r] : g_steps) std::printf(" %s wall | %s CPU |", preset.c_str(), preset.c_str());
    std::printf("\n|---|");
    for (std::size_t i = 0; i < g_steps.size(); ++i) std::printf("---:|---:|");
    std::printf("\n");
    for (const auto& phase : kPhases) {
      std::printf("| %s |", phase.c_str());
      for (const auto& [preset, r] : g_steps)
        std::printf(" %.1f | %.1f |", median(r.wall.at(phase)), median(r.cpu.at(phase)));
      std::printf("\n");
    }
    for (const auto& [preset, r] : g_steps)
      std::printf("\n%s: %lld parameters; CPU / wall of the whole step %.2f\n", preset.c_str(),
                  static_cast<long long>(r.params), median(r.cpu.at("step")) / std::max(1e-9, median(r.wall.at("step"))));
  }
  for (const auto& [preset, totals] : g_ops) {
    std::vector<std::pair<double, std::string>> order;
    double all = 0;
    for (const auto& [name, us] : totals.self_us) {
      order.emplace_back(us, name);
      all += us;
    }
    std::sort(order.rbegin(), order.rend());
    std::printf("\n## %s: operators by self CPU time under the profiler (all threads; %.1f ms of operator time per "
                "step, step wall %.1f ms with the profiler on)\n\n| operator | calls/step | self ms/step | share |\n"
                "|---|---:|---:|---:|\n",
                preset.c_str(), all / 1e3 / g_runs, totals.step_us / 1e3 / g_runs);
    for (std::size_t i = 0; i < order.size() && static_cast<int>(i) < g_top; ++i)
      std::printf("| %s | %.1f | %.2f | %.1f %% |\n", order[i].second.c_str(),
                  static_cast<double>(totals.calls.at(order[i].second)) / g_runs, order[i].first / 1e3 / g_runs,
                  all > 0 ? 100.0 * order[i].first / all : 0.0);
  }
}

}  // namespace

int main(int argc, char** argv) {
  bench_support::Flags flags;
  flags.int_flag("--runs=", &g_runs, 1);
  flags.int_flag("--threads=", &g_threads, 1);
  flags.int_flag("--batch=", &g_batch, 1);
  flags.int_flag("--crop=", &g_crop, 0);
  flags.int_flag("--top=", &g_top, 1);
  flags.int_flag("--clsa-layers=", &g_clsa_layers, 0);
  flags.string_flag("--scan=", &g_scan);
  std::vector<char*> args = flags.take(argc, argv);
  try {
    scan();
    torch::set_num_threads(g_threads);
    for (const std::string preset : {"cpu", "paper"}) {
      benchmark::RegisterBenchmark(("step/" + preset).c_str(), BM_Step, preset)
          ->Iterations(g_runs)
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("ops/" + preset).c_str(), BM_Ops, preset)
          ->Iterations(g_runs)
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond);
    }
    int n = static_cast<int>(args.size());
    benchmark::Initialize(&n, args.data());
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    printTables();
  } catch (const Error& e) {
    std::fprintf(stderr, "bench_training: %s\n", e.what());
    return 1;
  }
  return 0;
}
