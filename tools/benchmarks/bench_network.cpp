// SmacNet and the whole SMAC-Seg pipeline on one HDL-64E scan (by default the bundled
// data/samples/sim_hdl64.bin, 118,773 points) at 64 x 2048, for the shipped "cpu" preset and
// the "paper" preset:
//   pipeline/<preset>  one iteration = one PanopticPipeline::segment() of the scan, timed
//                      stage by stage through the pipeline's stage observer: projection |
//                      network (NetBackend::predict) | post-network: foreground selection,
//                      BEV grid, SMA's MLP, SMA, BFS, instance ids, back-projection (pixels
//                      -> every point), voting.
//   blocks/<preset>    one iteration = one forward pass observed block by block (time and
//                      whether every block's input and output are channels_last).
//   clsa/ops_vs_fused/<preset>  one CLSA convolution without gradients: LibTorch ops vs
//                      the fused kernel, alternating.
//   conv3x3/<layout>   the layout reference: one 3x3 convolution 32 -> 32 at 64 x 2048.
//   flops/<preset>     the FLOPs of one forward pass, block by block (LibTorch's profiler for
//                      convolutions and matrix products, the CLSA kernels from their shapes);
//                      with blocks/<preset> in the same run, each block's achieved GFLOP/s.
//   gemm/<M>x<K>x<N>   a float matrix product at the sizes of the network's convolutions (as
//                      im2col GEMMs) and a large square one: the rate the machine reaches.
// The FLOP table gives the machine's peak: cores x 32 FLOP per cycle (AVX2, two FMA units)
// x the highest clock /proc/cpuinfo reports.
// After the runs, markdown tables give medians over the iterations (--runs=N, default 11).
// Options: --model=PATH (cpu preset weights; default $PCL_SMAC_MODEL, then the shipped
// data/models/default.smac, else random weights: the timing does not depend on them),
// --scan=PATH (.bin), --runs=N, --threads=N (LibTorch threads, default 2).
#include <algorithm>
#include <array>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include "bench_support.h"
#include "network_flops.h"
#include "pcl_smac/core/io/data_paths.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/pipeline/panoptic_pipeline.h"
#include "pcl_smac/net/net_backend.h"
#include "pcl_smac/net/image_tensors.h"

using namespace pcl_smac;
using namespace pcl_smac::net;

namespace {
using Clock = std::chrono::steady_clock;
using bench_support::median;
constexpr auto kCL = at::MemoryFormat::ChannelsLast;

int g_runs = 11;
int g_threads = 2;
std::string g_model, g_scan;

double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

// Wall time and the CPU time of the whole process (all threads): on a machine shared with
// other work the wall time grows with the load, the CPU time much less.
struct Stamp {
  Clock::time_point wall;
  double cpu_ms;
};
Stamp stamp() { return {Clock::now(), bench_support::processCpuMs()}; }

const Cloud& scan() {
  static const Cloud cloud = [] {
    Cloud c;
    readBin(g_scan.empty() ? dataFile("samples/sim_hdl64.bin") : g_scan, c);
    return c;
  }();
  return cloud;
}

const ClassConfig& classes() {
  static const ClassConfig c = ClassConfig::loadDefault();
  return c;
}

std::string cpuModelPath() {
  if (!g_model.empty()) return g_model;
  if (const char* env = std::getenv("PCL_SMAC_MODEL")) return env;
  try {
    return dataFile("models/default.smac");
  } catch (const Error&) {
    return "";
  }
}

// The backend of a preset: the model file for "cpu" when there is one, random weights
// otherwise (same architecture, same cost).
struct Model {
  std::shared_ptr<NetBackend> backend;
  std::string weights;  // file or "random"
};

Model makeModel(const std::string& preset) {
  Model m;
  const std::string path = preset == "cpu" ? cpuModelPath() : "";
  LoadedModel loaded;
  if (!path.empty()) {
    loaded = readModel(path, classes().numClasses());
    if (loaded.info.config.describe() != NetConfig::cpu().describe())
      std::fprintf(stderr, "note: %s is not the cpu preset (%s)\n", path.c_str(), loaded.info.config.describe().c_str());
    m.weights = path;
  } else {
    torch::manual_seed(1);
    loaded.info.config = NetConfig::preset(preset);
    loaded.info.config.num_classes = classes().numClasses();
    loaded.net = SmacNet(loaded.info.config);
    m.weights = "random";
  }
  m.backend = std::make_shared<NetBackend>(std::move(loaded), preset);
  m.backend->setNumberOfThreads(g_threads);
  return m;
}

// ---------------------------------------------------------------------------------------
struct PipelineRow {
  std::string weights, describe;
  int64_t params = 0;
  std::map<std::string, std::vector<double>> stage;  // stage -> per-run wall ms
  std::map<std::string, std::vector<double>> cpu;    // stage -> per-run process CPU ms
  std::size_t points = 0, foreground = 0, instances = 0;
};
std::map<std::string, PipelineRow> g_pipeline;
// The pipeline's stages (core/stage_observer.h), as the tables show them.
const std::vector<std::string> kStages{"projection", "network", "foreground", "bev_grid", "sma_mlp", "sma",
                                       "bfs",        "instances", "back_projection", "voting"};

// Times PanopticPipeline::segment() itself, stage by stage, through its stage observer.
void BM_Pipeline(benchmark::State& state, const std::string& preset) {
  const Model model = makeModel(preset);
  NetBackend& backend = *model.backend;
  const Cloud& cloud = scan();
  PanopticPipeline pipeline(model.backend, classes(), pipelineParams(backend.info()), backend.sensor());
  PipelineRow& row = g_pipeline[preset];
  row.weights = model.weights;
  row.describe = backend.info().config.describe();
  row.params = parameterCount(*backend.network());
  row.points = cloud.size();
  const PanopticResult warm_up = pipeline.segment(cloud);
  row.foreground = warm_up.foreground_pixels;
  row.instances = warm_up.instance_count;
  std::map<std::string, double> wall, cpu;  // this run's time per stage (summed over repeats)
  Stamp last = stamp();
  pipeline.setStageObserver([&](const char* name) {
    const Stamp now = stamp();
    wall[name] += ms(last.wall, now.wall);
    cpu[name] += now.cpu_ms - last.cpu_ms;
    last = now;
  });
  for (auto _ : state) {
    wall.clear();
    cpu.clear();
    const Stamp t0 = stamp();
    last = t0;
    const PanopticResult result = pipeline.segment(cloud);
    const Stamp t1 = stamp();
    benchmark::DoNotOptimize(result.labels.data());
    double post_wall = 0, post_cpu = 0;
    for (const std::string& name : kStages) {
      row.stage[name].push_back(wall[name]);
      row.cpu[name].push_back(cpu[name]);
      if (name != "projection" && name != "network") post_wall += wall[name], post_cpu += cpu[name];
    }
    row.stage["post_network"].push_back(post_wall);
    row.cpu["post_network"].push_back(post_cpu);
    row.stage["total"].push_back(ms(t0.wall, t1.wall));
    row.cpu["total"].push_back(t1.cpu_ms - t0.cpu_ms);
    state.SetIterationTime(std::chrono::duration<double>(t1.wall - t0.wall).count());
  }
  pipeline.setStageObserver({});
  state.counters["network_ms"] = median(row.stage["network"]);
  state.counters["post_network_ms"] = median(row.stage["post_network"]);
  state.counters["fps"] = 1000.0 / median(row.stage["total"]);
  state.SetLabel(model.weights);
}

// ---------------------------------------------------------------------------------------
struct BlockRow {
  std::vector<int64_t> out_shape;
  bool in_cl = true, out_cl = true;
  std::vector<double> ms;
};
struct BlocksResult {
  std::vector<std::string> order;
  std::map<std::string, BlockRow> blocks;
  std::vector<double> forward_ms, forward_cpu_ms;
};
std::map<std::string, BlocksResult> g_blocks;

void BM_Blocks(benchmark::State& state, const std::string& preset) {
  const Model model = makeModel(preset);
  SmacNet net = model.backend->network();
  torch::NoGradGuard no_grad;
  const RangeImage image = RangeProjection(model.backend->sensor(), model.backend->info().normalization).project(scan());
  const auto [input, geometry] = imageTensors(image);
  BlocksResult& res = g_blocks[preset];
  const BlockObserver observer = [&res](const std::string& name, const torch::Tensor& in, const torch::Tensor& out,
                                        double t) {
    auto it = res.blocks.find(name);
    if (it == res.blocks.end()) {
      res.order.push_back(name);
      it = res.blocks.emplace(name, BlockRow()).first;
      it->second.out_shape = out.sizes().vec();
    }
    it->second.in_cl = it->second.in_cl && in.is_contiguous(kCL);
    it->second.out_cl = it->second.out_cl && out.is_contiguous(kCL);
    it->second.ms.push_back(t);
  };
  net->forward(input, geometry);  // warm-up (oneDNN primitives), not observed
  for (auto _ : state) {
    const Stamp t0 = stamp();
    benchmark::DoNotOptimize(net->forward(input, geometry, observer).logits);
    const Stamp t1 = stamp();
    res.forward_ms.push_back(ms(t0.wall, t1.wall));
    res.forward_cpu_ms.push_back(t1.cpu_ms - t0.cpu_ms);
  }
  bool all_cl = true;
  for (const auto& [name, b] : res.blocks) all_cl = all_cl && b.in_cl && b.out_cl;
  state.counters["channels_last"] = all_cl ? 1 : 0;
  state.counters["forward_ms"] = median(res.forward_ms);
}

// The layout reference: 3x3 convolution 32 -> 32 at 64 x 2048, NCHW vs NHWC.
std::map<std::string, std::vector<double>> g_conv;

void BM_Conv3x3(benchmark::State& state, bool channels_last) {
  torch::set_num_threads(g_threads);
  torch::NoGradGuard no_grad;
  torch::nn::Conv2d conv(torch::nn::Conv2dOptions(32, 32, 3).padding(1).bias(false));
  auto x = torch::randn({1, 32, 64, 2048});
  if (channels_last) {
    x = x.contiguous(kCL);
    conv->weight.set_data(conv->weight.contiguous(kCL));
  }
  conv(x);  // warm-up
  auto& v = g_conv[channels_last ? "channels_last" : "nchw"];
  for (auto _ : state) {
    const auto t0 = Clock::now();
    benchmark::DoNotOptimize(conv(x));
    v.push_back(ms(t0, Clock::now()));
  }
}

// One CLSA convolution (cross K = 3) at 64 x 2048 without gradients, of the cpu preset
// (16 channels, MLP hidden 8) or the paper preset (32, 32): the LibTorch-ops path
// (forwardOps) and the fused kernel (forward), timed alternately within each iteration
// so that both see the same machine load.
std::map<std::string, std::map<std::string, std::vector<double>>> g_clsa;

void BM_ClsaPaths(benchmark::State& state, const std::string& preset) {
  torch::set_num_threads(g_threads);
  torch::manual_seed(1);
  torch::NoGradGuard no_grad;
  const NetConfig config = NetConfig::preset(preset);
  const int channels = config.base_width;
  ClsaConv clsa(channels, channels, NeighbourhoodShape::Cross, 3, config.clsa_hidden);
  clsa->eval();
  const auto x = torch::randn({1, channels, 64, 2048}).contiguous(kCL);
  auto geometry = torch::randn({1, 5, 64, 2048}) * 10.0;
  geometry.select(1, 4).copy_((torch::rand({1, 64, 2048}) > 0.1).to(torch::kFloat));
  geometry = geometry.contiguous(kCL);
  clsa(x, geometry);  // warm-up
  clsa->forwardOps(x, geometry);
  double max_diff = 0;
  for (auto _ : state) {
    auto t0 = Clock::now();
    const auto a = clsa->forwardOps(x, geometry);
    auto t1 = Clock::now();
    const auto b = clsa(x, geometry);
    auto t2 = Clock::now();
    g_clsa[preset]["ops"].push_back(ms(t0, t1));
    g_clsa[preset]["fused"].push_back(ms(t1, t2));
    max_diff = std::max(max_diff, static_cast<double>((a - b).abs().max().item<float>()));
  }
  state.counters["max_abs_diff"] = max_diff;
}

// FLOPs of one forward pass per block (counted once; they do not depend on the weights).
std::map<std::string, std::vector<bench_flops::BlockFlops>> g_flops;

void BM_Flops(benchmark::State& state, const std::string& preset) {
  const Model model = makeModel(preset);
  SmacNet net = model.backend->network();
  const RangeImage image = RangeProjection(model.backend->sensor(), model.backend->info().normalization).project(scan());
  const auto [input, geometry] = imageTensors(image);
  for (auto _ : state) g_flops[preset] = bench_flops::countForwardFlops(net, input, geometry);
  double total = 0;
  for (const auto& b : g_flops[preset]) total += b.total();
  state.counters["gflop"] = total * 1e-9;
}

// A float matrix product M x K times K x N on the LibTorch threads.
std::map<std::string, std::vector<double>> g_gemm;  // "MxKxN" -> ms per product
const std::vector<std::array<int64_t, 3>> kGemmSizes{
    {131072, 144, 16},  // a 3x3 convolution 16 -> 16 at 64 x 2048 as an im2col GEMM (cpu preset)
    {131072, 16, 16},   // a 1x1 convolution 16 -> 16 at 64 x 2048
    {32768, 288, 32},   // a 3x3 convolution 32 -> 32 at 32 x 1024
    {1024, 1024, 1024}  // large and square: near the machine's peak
};

void BM_Gemm(benchmark::State& state, std::array<int64_t, 3> mkn) {
  torch::set_num_threads(g_threads);
  torch::NoGradGuard no_grad;
  const auto a = torch::randn({mkn[0], mkn[1]}), b = torch::randn({mkn[1], mkn[2]});
  auto c = torch::mm(a, b);  // warm-up
  auto& v = g_gemm[std::to_string(mkn[0]) + "x" + std::to_string(mkn[1]) + "x" + std::to_string(mkn[2])];
  for (auto _ : state) {
    const auto t0 = Clock::now();
    torch::mm_out(c, a, b);
    benchmark::DoNotOptimize(c.data_ptr<float>());
    v.push_back(ms(t0, Clock::now()));
  }
}

// The machine's peak in GFLOP/s on `cores` cores: 32 FLOP per cycle and core (AVX2, two
// 8-wide FMA units) at the highest clock /proc/cpuinfo reports; 0 when it reports none.
double peakGflops(int cores) {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  double mhz = 0;
  while (std::getline(f, line))
    if (line.rfind("cpu MHz", 0) == 0) mhz = std::max(mhz, std::atof(line.substr(line.find(':') + 1).c_str()));
  return cores * 32.0 * mhz * 1e-3;
}

void printFlopTables() {
  if (g_flops.empty() && g_gemm.empty()) return;
  const double peak = peakGflops(g_threads);
  std::printf("\n## Where the time goes: FLOPs per forward pass and the rate reached (%d threads; peak %.1f GFLOP/s =\n"
              "%d cores x 32 FLOP/cycle x the highest clock in /proc/cpuinfo)\n",
              g_threads, peak, g_threads);
  for (const auto& [preset, blocks] : g_flops) {
    const auto timed = g_blocks.find(preset);
    std::printf("\n### %s preset\n\n| block | MFLOP (profiled) | MFLOP (CLSA kernels) | MFLOP | ms | GFLOP/s | %% of peak |\n"
                "|---|---:|---:|---:|---:|---:|---:|\n", preset.c_str());
    double total = 0, total_ms = 0;
    for (const auto& b : blocks) {
      double t = 0;
      if (timed != g_blocks.end() && timed->second.blocks.count(b.block)) t = median(timed->second.blocks.at(b.block).ms);
      total += b.total();
      total_ms += t;
      const double rate = t > 0 ? b.total() / (t * 1e6) : 0;
      std::printf("| %s | %.1f | %.1f | %.1f | %.2f | %.2f | %.1f |\n", b.block.c_str(), b.profiled * 1e-6, b.clsa * 1e-6,
                  b.total() * 1e-6, t, rate, peak > 0 ? 100 * rate / peak : 0.0);
    }
    const double rate = total_ms > 0 ? total / (total_ms * 1e6) : 0;
    std::printf("| whole forward | | | %.1f | %.2f | %.2f | %.1f |\n", total * 1e-6, total_ms, rate,
                peak > 0 ? 100 * rate / peak : 0.0);
  }
  if (!g_gemm.empty()) {
    std::printf("\n| matrix product M x K x N | ms | GFLOP/s | %% of peak |\n|---|---:|---:|---:|\n");
    for (const auto& mkn : kGemmSizes) {
      const std::string key = std::to_string(mkn[0]) + "x" + std::to_string(mkn[1]) + "x" + std::to_string(mkn[2]);
      if (!g_gemm.count(key)) continue;
      const double t = median(g_gemm[key]), rate = 2.0 * mkn[0] * mkn[1] * mkn[2] / (t * 1e6);
      std::printf("| %s | %.3f | %.2f | %.1f |\n", key.c_str(), t, rate, peak > 0 ? 100 * rate / peak : 0.0);
    }
  }
  if (g_conv.count("channels_last")) {
    const double t = median(g_conv["channels_last"]), rate = 2.0 * 32 * 32 * 9 * 64 * 2048 / (t * 1e6);
    std::printf("| 3x3 convolution 32 -> 32 at 64 x 2048, channels_last (oneDNN) | %.3f | %.2f | %.1f |\n", t, rate,
                peak > 0 ? 100 * rate / peak : 0.0);
  }
}

// ---------------------------------------------------------------------------------------
std::string shape(const std::vector<int64_t>& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) out += (i ? "x" : "") + std::to_string(s[i]);
  return out;
}

void printTables() {
  if (!g_pipeline.empty()) {
    std::printf("\n## Pipeline, %zu-point scan, 64 x 2048, %d LibTorch threads, median of %d runs (ms)\n\n",
                scan().size(), g_threads, g_runs);
    std::printf("| preset | weights | params | network | post-network | total | FPS | projection | foreground | "
                "BEV grid | SMA MLP | SMA | BFS | instance ids | back-projection | voting |\n");
    std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (const auto& [preset, r] : g_pipeline) {
      auto m = [&](const char* s) { return median(r.stage.at(s)); };
      std::printf("| %s | %s | %lld | %.1f | %.1f | %.1f | %.2f | %.1f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.1f | %.2f |\n",
                  preset.c_str(), r.weights.c_str(), static_cast<long long>(r.params), m("network"), m("post_network"),
                  m("total"), 1000.0 / m("total"), m("projection"), m("foreground"), m("bev_grid"), m("sma_mlp"),
                  m("sma"), m("bfs"), m("instances"), m("back_projection"), m("voting"));
    }
    std::printf("\nSame stages, process CPU time (all threads), median ms:\n\n");
    std::printf("| preset | network | post-network | total | projection | foreground | BEV grid | SMA MLP | SMA | BFS | "
                "instance ids | back-projection | voting |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (const auto& [preset, r] : g_pipeline) {
      auto c = [&](const char* s) { return median(r.cpu.at(s)); };
      std::printf("| %s | %.1f | %.1f | %.1f | %.1f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.1f | %.2f |\n",
                  preset.c_str(), c("network"), c("post_network"), c("total"), c("projection"), c("foreground"),
                  c("bev_grid"), c("sma_mlp"), c("sma"), c("bfs"), c("instances"), c("back_projection"), c("voting"));
    }
    for (const auto& [preset, r] : g_pipeline)
      std::printf("\n%s: %s; %zu foreground pixels, %zu instances (first run)\n", preset.c_str(),
                  r.describe.c_str(), r.foreground, r.instances);
  }
  if (!g_blocks.empty()) {
    std::printf("\n## Blocks of one forward pass, median ms over %d runs\n\n| block |", g_runs);
    for (const auto& [preset, r] : g_blocks) std::printf(" %s output | %s ms | %s in/out channels_last |",
                                                         preset.c_str(), preset.c_str(), preset.c_str());
    std::printf("\n|---|");
    for (std::size_t i = 0; i < g_blocks.size(); ++i) std::printf("---|---:|---|");
    std::printf("\n");
    const auto& order = g_blocks.begin()->second.order;
    for (const auto& name : order) {
      std::printf("| %s |", name.c_str());
      for (const auto& [preset, r] : g_blocks) {
        const auto it = r.blocks.find(name);
        if (it == r.blocks.end()) {
          std::printf(" - | - | - |");
          continue;
        }
        std::printf(" %s | %.2f | %s/%s |", shape(it->second.out_shape).c_str(), median(it->second.ms),
                    it->second.in_cl ? "yes" : "NO", it->second.out_cl ? "yes" : "NO");
      }
      std::printf("\n");
    }
    std::printf("| whole forward |");
    for (const auto& [preset, r] : g_blocks) std::printf(" | %.1f | |", median(r.forward_ms));
    std::printf("\n| whole forward, process CPU ms |");
    for (const auto& [preset, r] : g_blocks) std::printf(" | %.1f | |", median(r.forward_cpu_ms));
    std::printf("\n");
  }
  if (g_conv.count("nchw") && g_conv.count("channels_last")) {
    const double a = median(g_conv["nchw"]), b = median(g_conv["channels_last"]);
    std::printf("\n## 3x3 convolution 32 -> 32 at 64 x 2048: NCHW %.1f ms, channels_last %.1f ms (%.1fx)\n", a, b,
                b > 0 ? a / b : 0.0);
  }
  for (auto& [preset, v] : g_clsa) {
    const NetConfig config = NetConfig::preset(preset);
    const double a = median(v["ops"]), b = median(v["fused"]);
    std::printf("\n## CLSA convolution of the %s preset (%d -> %d, MLP hidden %d, cross K 3) at 64 x 2048, no gradients: "
                "LibTorch ops %.1f ms, fused kernel %.1f ms (%.2fx), median of %d alternating runs\n",
                preset.c_str(), config.base_width, config.base_width, config.clsa_hidden, a, b, b > 0 ? a / b : 0.0,
                g_runs);
  }
}

}  // namespace

int main(int argc, char** argv) {
  bench_support::Flags flags;
  flags.int_flag("--runs=", &g_runs, 1);
  flags.int_flag("--threads=", &g_threads, 1);
  flags.string_flag("--model=", &g_model);
  flags.string_flag("--scan=", &g_scan);
  std::vector<char*> args = flags.take(argc, argv);
  try {
    scan();
    torch::set_num_threads(g_threads);
    for (const std::string preset : {"cpu", "paper"}) {
      benchmark::RegisterBenchmark(("pipeline/" + preset).c_str(), BM_Pipeline, preset)
          ->Iterations(g_runs)
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("blocks/" + preset).c_str(), BM_Blocks, preset)
          ->Iterations(g_runs)
          ->UseRealTime()
          ->Unit(benchmark::kMillisecond);
    }
    for (const std::string preset : {"cpu", "paper"})
      benchmark::RegisterBenchmark(("clsa/ops_vs_fused/" + preset).c_str(), BM_ClsaPaths, preset)
          ->Iterations(g_runs)
          ->UseRealTime()
          ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("conv3x3/nchw", BM_Conv3x3, false)->Iterations(g_runs)->UseRealTime()->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("conv3x3/channels_last", BM_Conv3x3, true)
        ->Iterations(g_runs)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
    for (const std::string preset : {"cpu", "paper"})
      benchmark::RegisterBenchmark(("flops/" + preset).c_str(), BM_Flops, preset)->Iterations(1)->Unit(benchmark::kMillisecond);
    for (const auto& mkn : kGemmSizes)
      benchmark::RegisterBenchmark(
          ("gemm/" + std::to_string(mkn[0]) + "x" + std::to_string(mkn[1]) + "x" + std::to_string(mkn[2])).c_str(),
          BM_Gemm, mkn)
          ->Iterations(g_runs)
          ->UseRealTime()
          ->Unit(benchmark::kMillisecond);
    if (bench_support::runBenchmarks(args) != 0) return 2;
    printTables();
    printFlopTables();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_network: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
