// int8 against float for the network's convolutions, on this machine's LibTorch: is
// quantised inference worth building? One benchmark per convolution shape of the shipped
// network at its 64 x 1024 input (and the half-resolution one), each iteration timing, in
// the same process and alternating:
//   float     torch::conv2d on a channels_last float input (oneDNN), inference mode;
//   int8      quantized::conv2d on a quint8 input with qint8 per-channel weights, prepacked
//             once (the oneDNN quantised engine, or the one --qengine names);
//   int8+io   the same with the quantisation of the input and the dequantisation of the
//             output, which a network whose other layers stay float pays at every such layer.
// Counters: medians in ms and the ratios float / int8, and the largest error of the int8
// output against the float one relative to the float output's largest magnitude.
// Options: --runs=N (default 21), --threads=N (LibTorch threads, default 2), --qengine=onednn|qnnpack.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <ATen/core/dispatch/Dispatcher.h>
#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include "bench_support.h"

namespace {
using Clock = std::chrono::steady_clock;
using bench_support::median;

int g_runs = 21;
int g_threads = 2;
std::string g_qengine = "onednn";

struct Shape {
  const char* name;
  int in, out, kernel, height, width;
};

// The shipped network's convolutions by shape (docs/network.md, "Where the time goes").
const Shape kShapes[] = {
    {"3x3_16to16_64x1024", 16, 16, 3, 64, 1024},
    {"3x3_32to16_64x1024", 32, 16, 3, 64, 1024},
    {"1x1_16to16_64x1024", 16, 16, 1, 64, 1024},
    {"3x3_32to32_32x512", 32, 32, 3, 32, 512},
};

double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

c10::IValue callOp(const char* name, const char* overload, std::vector<c10::IValue> args) {
  const auto op = c10::Dispatcher::singleton().findSchemaOrThrow(name, overload);
  torch::jit::Stack stack(std::move(args));
  op.callBoxed(&stack);
  return stack.back();
}

void BM_Int8VsFloat(benchmark::State& state, Shape s) {
  torch::set_num_threads(g_threads);
  at::globalContext().setQEngine(g_qengine == "qnnpack" ? at::QEngine::QNNPACK : at::QEngine::ONEDNN);
  c10::InferenceMode guard;
  torch::manual_seed(1);
  const int pad = s.kernel / 2;
  const auto x = torch::relu(torch::randn({1, s.in, s.height, s.width})).contiguous(torch::MemoryFormat::ChannelsLast);
  const auto w = torch::randn({s.out, s.in, s.kernel, s.kernel}) * (1.0 / std::sqrt(s.in * s.kernel * s.kernel));
  const auto b = torch::randn({s.out}) * 0.1;
  const auto wl = w.contiguous(torch::MemoryFormat::ChannelsLast);
  const auto reference = torch::conv2d(x, wl, b, 1, pad);
  // Scales as a calibration pass would choose them: the input's and output's ranges.
  const double in_scale = x.max().item<double>() / 255.0;
  const double out_min = reference.min().item<double>(), out_max = reference.max().item<double>();
  const double out_scale = (out_max - out_min) / 255.0;
  const int64_t out_zero = static_cast<int64_t>(std::round(-out_min / out_scale));
  const auto w_scales = w.abs().amax({1, 2, 3}).clamp_min(1e-8) / 127.0;
  const auto wq = torch::quantize_per_channel(w, w_scales.to(torch::kDouble), torch::zeros({s.out}, torch::kLong), 0, torch::kQInt8);
  const c10::IValue packed =
      callOp("quantized::conv2d_prepack", "", {wq, c10::optional<at::Tensor>(b), c10::List<int64_t>({1, 1}),
                                           c10::List<int64_t>({pad, pad}), c10::List<int64_t>({1, 1}), int64_t{1}});
  const auto quantize = [&](const torch::Tensor& t) { return torch::quantize_per_tensor(t, in_scale, 0, torch::kQUInt8); };
  const auto xq = quantize(x);
  const auto int8 = [&](const torch::Tensor& q) {
    return callOp("quantized::conv2d", "new", {q, packed, out_scale, out_zero}).toTensor();
  };
  const double error = (int8(xq).dequantize() - reference).abs().max().item<double>() /
                       std::max(std::abs(out_min), std::abs(out_max));
  std::vector<double> f_ms, q_ms, qio_ms;
  for (int i = 0; i < 2; ++i) torch::conv2d(x, wl, b, 1, pad), int8(xq), int8(quantize(x)).dequantize();  // warm-up
  for (auto _ : state) {
    auto t = Clock::now();
    benchmark::DoNotOptimize(torch::conv2d(x, wl, b, 1, pad));
    f_ms.push_back(msSince(t));
    t = Clock::now();
    benchmark::DoNotOptimize(int8(xq));
    q_ms.push_back(msSince(t));
    t = Clock::now();
    benchmark::DoNotOptimize(int8(quantize(x)).dequantize());
    qio_ms.push_back(msSince(t));
    state.SetIterationTime(f_ms.back() / 1000.0);
  }
  const double f = median(f_ms), q = median(q_ms), qio = median(qio_ms);
  state.counters["float_ms"] = f;
  state.counters["int8_ms"] = q;
  state.counters["int8_io_ms"] = qio;
  state.counters["float_over_int8"] = f / q;
  state.counters["float_over_int8_io"] = f / qio;
  state.counters["rel_error"] = error;
  std::printf("| %s | %d | %s | %.2f | %.2f | %.2f | %.2fx | %.2fx | %.4f |\n", s.name, g_threads, g_qengine.c_str(), f, q,
              qio, f / q, f / qio, error);
}

}  // namespace

int main(int argc, char** argv) {
  bench_support::Flags flags;
  flags.int_flag("--runs=", &g_runs, 1);
  flags.int_flag("--threads=", &g_threads, 1);
  flags.string_flag("--qengine=", &g_qengine);
  std::vector<char*> args = flags.take(argc, argv);
  try {
    if (g_qengine != "onednn" && g_qengine != "qnnpack") throw std::runtime_error("--qengine must be onednn or qnnpack");
    for (const Shape& s : kShapes)
      benchmark::RegisterBenchmark((std::string("int8_vs_float/") + s.name).c_str(), BM_Int8VsFloat, s)
          ->Iterations(g_runs)
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond);
    std::printf("| convolution | threads | qengine | float ms | int8 ms | int8 with (de)quantisation ms | float / int8 | "
                "float / int8 with io | max error / max output |\n|---|---:|---|---:|---:|---:|---:|---:|---:|\n");
    if (bench_support::runBenchmarks(args) != 0) return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_int8: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
