// Projection and KNN back-projection on a 123k-point HDL-64E scan: the first real
// SemanticKITTI frame when ../shared/data is present, else a seeded synthetic scan of
// the same size. Baseline in the same process: the plain pixel lookup.
#include <chrono>
#include <filesystem>
#include <map>
#include <random>

#include <benchmark/benchmark.h>

#include "bench_support.h"

#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/core/range/knn.h"
#include "pcl_smac/core/range/range_projection.h"

using namespace pcl_smac;

namespace {

const Cloud& scan() {
  static Cloud cloud = [] {
    Cloud c;
    const std::string real = std::string(PCL_SMAC_SHARED_DATA) + "/semantickitti/sequences/00/velodyne/000000.bin";
    if (std::filesystem::exists(real)) {
      readBin(real, c);
      return c;
    }
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> az(-M_PI, M_PI), el(-0.43f, 0.05f), rr(2.0f, 60.0f);
    c.resize(123000);
    for (auto& p : c) {
      const float a = az(rng), e = el(rng), r = rr(rng);
      p.x = r * std::cos(e) * std::cos(a);
      p.y = r * std::cos(e) * std::sin(a);
      p.z = r * std::sin(e);
      p.intensity = 0.3f;
    }
    return c;
  }();
  return cloud;
}

void BM_Projection(benchmark::State& state) {
  const RangeProjection proj(SensorParams::hdl64());
  for (auto _ : state) benchmark::DoNotOptimize(proj.project(scan()));
  state.counters["points"] = static_cast<double>(scan().size());
}

std::vector<int> pixelLabels(const RangeImage& img) {
  std::vector<int> labels(img.pixelCount(), 0);
  for (std::size_t p = 0; p < labels.size(); ++p) labels[p] = img.pixel_point[p] >= 0 ? 1 + (p % 19) : 0;
  return labels;
}

void BM_PixelLookup(benchmark::State& state) {
  const RangeImage img = RangeProjection(SensorParams::hdl64()).project(scan());
  const auto labels = pixelLabels(img);
  for (auto _ : state) benchmark::DoNotOptimize(pixelLookupLabels(img, labels));
}

void BM_Knn(benchmark::State& state) {
  const RangeImage img = RangeProjection(SensorParams::hdl64()).project(scan());
  const auto labels = pixelLabels(img);
  KnnParams p;
  p.k = p.window = static_cast<int>(state.range(0));
  p.k = state.range(0) == 5 ? 5 : 7;
  p.cutoff = state.range(0) == 5 ? 1.0f : 2.0f;
  for (auto _ : state) benchmark::DoNotOptimize(knnLabelTransfer(img, scan(), labels, 20, p));
}

// The KNN vote and its reference implementation alternately in each iteration (same load);
// the fast path on `threads` threads. Counters: medians and their ratio, and whether every
// iteration gave the same labels.
void compareWithReference(benchmark::State& state, const RangeImage& img, const std::vector<int>& labels,
                          int num_labels, const KnnParams& p, int threads) {
  std::vector<double> fast, reference;
  bool same = true;
  using Clock = std::chrono::steady_clock;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    const auto a = knnLabelTransferReference(img, scan(), labels, num_labels, p);
    const auto t1 = Clock::now();
    const auto b = knnLabelTransfer(img, scan(), labels, num_labels, p, threads);
    const auto t2 = Clock::now();
    reference.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    fast.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
    same = same && a == b;
    state.SetIterationTime(std::chrono::duration<double>(t2 - t1).count());
  }
  state.counters["fast_ms"] = bench_support::median(fast);
  state.counters["reference_ms"] = bench_support::median(reference);
  state.counters["speed_up"] = bench_support::median(reference) / bench_support::median(fast);
  state.counters["same_labels"] = same ? 1 : 0;
}

KnnParams knnParams(int size) {
  KnnParams p;
  p.k = p.window = size;
  p.cutoff = size == 5 ? 1.0f : 2.0f;
  return p;
}

// With 60 joint (class, instance) labels in regions of 8 x 16 pixels, whatever the ranges;
// window and k 5 (SalsaNext) or 7 (CENet).
void BM_KnnVsReference(benchmark::State& state) {
  const RangeImage img = RangeProjection(SensorParams::hdl64()).project(scan());
  std::vector<int> labels(img.pixelCount(), 0);
  for (std::size_t p = 0; p < labels.size(); ++p)
    labels[p] = img.pixel_point[p] >= 0 ? 1 + static_cast<int>((p / img.width / 8) * 7 + (p % img.width) / 16) % 59 : 0;
  compareWithReference(state, img, labels, 60, knnParams(static_cast<int>(state.range(0))),
                       static_cast<int>(state.range(1)));
}

// With the real frame's own labels: each pixel takes the joint id of its winner point's
// (class, instance) label, as the pipeline votes on a prediction's. Needs ../shared/data.
void BM_KnnVsReferenceGroundTruth(benchmark::State& state) {
  const std::string path = std::string(PCL_SMAC_SHARED_DATA) + "/semantickitti/sequences/00/labels/000000.label";
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("needs ../shared/data (the real frame's labels)");
    return;
  }
  const std::vector<std::uint32_t> truth = readLabels(path, static_cast<long long>(scan().size()));
  const RangeImage img = RangeProjection(SensorParams::hdl64()).project(scan());
  std::map<std::uint32_t, int> ids;
  std::vector<int> labels(img.pixelCount(), 0);
  for (std::size_t p = 0; p < labels.size(); ++p)
    if (img.pixel_point[p] >= 0)
      labels[p] = ids.emplace(truth[img.pixel_point[p]], static_cast<int>(ids.size()) + 1).first->second;
  compareWithReference(state, img, labels, static_cast<int>(ids.size()) + 1,
                       knnParams(static_cast<int>(state.range(0))), static_cast<int>(state.range(1)));
}

void BM_ProjectionPlusKnn(benchmark::State& state) {
  const RangeProjection proj(SensorParams::hdl64());
  for (auto _ : state) {
    const RangeImage img = proj.project(scan());
    const auto labels = pixelLabels(img);
    benchmark::DoNotOptimize(knnLabelTransfer(img, scan(), labels, 20));
  }
}

}  // namespace

BENCHMARK(BM_Projection)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PixelLookup)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Knn)->Arg(5)->Arg(7)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KnnVsReference)->Args({5, 1})->Args({5, 2})->Args({7, 1})->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KnnVsReferenceGroundTruth)->Args({5, 1})->Args({5, 2})->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ProjectionPlusKnn)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
