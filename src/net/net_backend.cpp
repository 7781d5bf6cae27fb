#include "pcl_smac/net/net_backend.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include <dlfcn.h>

#include <c10/core/Allocator.h>
#include <c10/util/ThreadLocalDebugInfo.h>

#include "pcl_smac/core/bev/sma_windows.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/memory_reuse.h"
#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/pipeline/threads.h"
#include "pcl_smac/net/image_tensors.h"
#include "batch_norm_hook.h"

namespace pcl_smac::net {

NetBackend::NetBackend(LoadedModel model, std::string name, InferenceOptions options)
    : model_(std::move(model)), name_(std::move(name)), options_(options) {
  model_.net->eval();
  // Folding bakes the running statistics into the convolutions: not for a model that
  // normalises with each scan's own.
  if (options_.fold_batchnorm && !scanStatistics()) foldBatchNorm(*model_.net);
  if (options_.keep_freed_memory) keepFreedMemoryForReuse();
}

namespace {

/// Per-thread LibTorch memory reporting (the mechanism of the profiler's
/// profile_memory): the default CPU allocator reports every allocation and free of the
/// thread that installed it; this keeps the running total and its peak.
class PeakMemoryReporter : public c10::MemoryReportingInfoBase {
 public:
  void reportMemoryUsage(void*, int64_t alloc_size, int64_t, int64_t, c10::Device device) override {
    if (device.type() != c10::DeviceType::CPU) return;
    current_ += alloc_size;
    peak_ = std::max(peak_, current_);
  }
  bool memoryProfilingEnabled() const override { return true; }
  int64_t peak() const { return peak_; }

 private:
  int64_t current_ = 0, peak_ = 0;
};

/// Each image of the batch normalised with its own BatchNorm statistics while it lives.
struct PerImageBatchNormScope {
  PerImageBatchNormScope()
      : previous(detail::setBatchNormOverride({&detail::perImageBatchNorm, nullptr, /*in_eval=*/true})) {}
  ~PerImageBatchNormScope() { detail::setBatchNormOverride(previous); }
  PerImageBatchNormScope(const PerImageBatchNormScope&) = delete;
  PerImageBatchNormScope& operator=(const PerImageBatchNormScope&) = delete;
  detail::BatchNormOverride previous;
};

void checkImage(const RangeImage& image, std::size_t n) {
  if (image.input.size() != n * RangeImage::kInputChannels || image.xyz.size() != n * 3)
    throw Error("NetBackend::predict: range image buffers do not match its size");
}

}  // namespace

PixelPrediction NetBackend::predict(const RangeImage& image) {
  auto out = predictBatch({&image});
  return std::move(out.front());
}

std::vector<PixelPrediction> NetBackend::predictBatch(const std::vector<const RangeImage*>& images) {
  std::vector<PixelPrediction> out(images.size());
  if (images.empty()) return out;
  const int H = images.front()->height, W = images.front()->width;
  const std::size_t n = static_cast<std::size_t>(H) * static_cast<std::size_t>(W);
  for (std::size_t b = 0; b < images.size(); ++b) {
    const RangeImage& image = *images[b];
    if (image.height != H || image.width != W)
      throw Error("NetBackend::predictBatch: images of different sizes (" + std::to_string(H) + " x " +
                  std::to_string(W) + " and " + std::to_string(image.height) + " x " + std::to_string(image.width) +
                  ")");
    PixelPrediction& p = out[b];
    p.height = H;
    p.width = W;
    p.num_classes = model_.info.config.num_classes;
    p.feature_dim = model_.info.config.featureDim();
    p.semantic.assign(n, 0);
    p.offset_xy.assign(n * 2, 0.0f);
    p.features.assign(n * static_cast<std::size_t>(p.feature_dim), 0.0f);
    if (n > 0) checkImage(image, n);
  }
  if (n == 0) return out;
  std::optional<c10::InferenceMode> inference;
  std::optional<torch::NoGradGuard> no_grad;
  if (options_.inference_mode) inference.emplace();
  else no_grad.emplace();
  const ModelInfo::RemissionInput mode = model_.info.remission_input;
  const bool both = mode == ModelInfo::RemissionInput::kBoth;
  std::vector<torch::Tensor> inputs, flattened, geometries;
  for (const RangeImage* image : images) {
    auto [input, geometry] = imageTensors(*image);
    if (both) {
      flattened.push_back(input.clone());
      flattenRemission(flattened.back(), *image, model_.info.normalization);
    } else if (mode == ModelInfo::RemissionInput::kScanMean) {
      flattenRemission(input, *image, model_.info.normalization);
    }
    inputs.push_back(input);
    geometries.push_back(geometry);
  }
  // Both inputs go through the network in one batch: the per-pixel images, then the same
  // images with flattened remission.
  if (both) {
    inputs.insert(inputs.end(), flattened.begin(), flattened.end());
    const std::vector<torch::Tensor> same_geometry = geometries;
    geometries.insert(geometries.end(), same_geometry.begin(), same_geometry.end());
    flattened.clear();
  }
  // Mirrored copies of every input follow them in the same batch: columns reversed, y negated.
  // The input's y channel is normalised and multiplied by occupancy: (-y - m) / s = -yn - 2m/s.
  const bool mirror = options_.mirror_average;
  if (mirror) {
    const std::size_t unmirrored = inputs.size();
    const float shift = 2.0f * model_.info.normalization.mean[2] / model_.info.normalization.std[2];
    for (std::size_t k = 0; k < unmirrored; ++k) {
      torch::Tensor in = inputs[k].flip({3}).clone(torch::MemoryFormat::ChannelsLast);
      in.select(1, 2).copy_(-in.select(1, 2) - shift * in.select(1, 5));
      torch::Tensor geo = geometries[k].flip({3}).clone(torch::MemoryFormat::ChannelsLast);
      geo.select(1, 1).neg_();
      inputs.push_back(in);
      geometries.push_back(geo);
    }
  }
  // NaN/Inf never reach the network: the projection skips such points, and any left in
  // the buffers are zeroed here.
  auto input = torch::nan_to_num(torch::cat(inputs, 0), 0.0, 0.0, 0.0);
  auto geometry = torch::nan_to_num(torch::cat(geometries, 0), 0.0, 0.0, 0.0);
  inputs.clear();
  geometries.clear();
  std::optional<PerImageBatchNormScope> scan_statistics;
  if (scanStatistics()) scan_statistics.emplace();
  NetOutput net_out = model_.net->forward(input, geometry);
  scan_statistics.reset();
  torch::Tensor probabilities;
  if (mirror) {
    // The mirrored half mapped back: columns reversed again, dy negated. Probabilities and
    // offsets are averaged over both halves; the SMA features come from the unmirrored one.
    const int64_t half = net_out.logits.size(0) / 2;
    const auto direct = [half](const torch::Tensor& t) { return t.narrow(0, 0, half); };
    const auto mirrored = [half](const torch::Tensor& t) { return t.narrow(0, half, half).flip({3}); };
    const torch::Tensor p = torch::softmax(net_out.logits, 1);
    probabilities = (direct(p) + mirrored(p)) * 0.5;
    torch::Tensor back = mirrored(net_out.offsets).clone();
    back.select(1, 1).neg_();
    net_out.offsets = (direct(net_out.offsets) + back) * 0.5;
    net_out.features = direct(net_out.features);
  }
  if (both) {
    // The two remission passes are averaged: class probabilities, offsets and SMA features.
    const auto B = static_cast<int64_t>(images.size());
    const auto mean = [B](const torch::Tensor& t) { return (t.narrow(0, 0, B) + t.narrow(0, B, B)) * 0.5; };
    probabilities = mean(probabilities.defined() ? probabilities : torch::softmax(net_out.logits, 1));
    net_out.offsets = mean(net_out.offsets);
    net_out.features = mean(net_out.features);
  } else if (options_.confidence && !probabilities.defined()) {
    probabilities = torch::softmax(net_out.logits, 1);
  }
  // Averaged passes are classed by their mean probabilities, a single pass by its logits.
  const auto sem = (mirror || both ? probabilities : net_out.logits).argmax(1).to(torch::kInt).contiguous();
  torch::Tensor conf;
  if (options_.confidence) conf = probabilities.amax(1).to(torch::kFloat).contiguous();
  const auto off = net_out.offsets.permute({0, 2, 3, 1}).contiguous();
  const auto feat = net_out.features.permute({0, 2, 3, 1}).contiguous();
  const int* s = sem.data_ptr<int>();
  const float* o = off.data_ptr<float>();
  const float* f = feat.data_ptr<float>();
  for (std::size_t b = 0; b < images.size(); ++b) {
    PixelPrediction& p = out[b];
    const RangeImage& image = *images[b];
    for (std::size_t i = 0; i < n; ++i) p.semantic[i] = image.pixel_point[i] >= 0 ? s[b * n + i] : 0;
    if (conf.defined()) {
      const float* c = conf.data_ptr<float>();
      p.confidence.assign(n, 0.0f);
      for (std::size_t i = 0; i < n; ++i) p.confidence[i] = image.pixel_point[i] >= 0 ? c[b * n + i] : 0.0f;
    }
    std::copy_n(o + b * n * 2, n * 2, p.offset_xy.data());
    std::copy_n(f + b * p.features.size(), p.features.size(), p.features.data());
  }
  return out;
}

std::size_t NetBackend::estimateBatchBytes(std::size_t batch, int height, int width) {
  if (batch == 0 || height <= 0 || width <= 0) return 0;
  auto it = peak_by_height_.find(height);
  if (it == peak_by_height_.end()) {
    const int w = std::min(width, 128);
    RangeImage image;
    image.height = height;
    image.width = w;
    const std::size_t n = static_cast<std::size_t>(height) * static_cast<std::size_t>(w);
    image.input.assign(n * RangeImage::kInputChannels, 0.0f);
    image.range.assign(n, -1.0f);
    image.xyz.assign(n * 3, 0.0f);
    image.remission.assign(n, -1.0f);
    image.pixel_point.assign(n, -1);
    auto reporter = std::make_shared<PeakMemoryReporter>();
    {
      c10::DebugInfoGuard guard(c10::DebugInfoKind::PROFILER_STATE, reporter);
      predictBatch({&image});
    }
    it = peak_by_height_.emplace(height, std::make_pair(w, static_cast<std::size_t>(reporter->peak()))).first;
  }
  const auto [w, peak] = it->second;
  // Linear in the pixels (rounded up) and the batch.
  const std::size_t per_image = (peak * static_cast<std::size_t>(width) + static_cast<std::size_t>(w) - 1) /
                                static_cast<std::size_t>(w);
  return batch * per_image;
}

std::vector<float> NetBackend::smaAttentionLogits(const std::vector<float>& cell_features, std::size_t n) {
  const auto F = static_cast<std::size_t>(model_.info.config.featureDim());
  if (cell_features.size() != n * F)
    throw Error("smaAttentionLogits: " + std::to_string(cell_features.size()) + " feature values for " +
                std::to_string(n) + " cells of width " + std::to_string(F));
  if (n == 0) return {};
  std::optional<c10::InferenceMode> inference;
  std::optional<torch::NoGradGuard> no_grad;
  if (options_.inference_mode) inference.emplace();
  else no_grad.emplace();
  const auto f = torch::from_blob(const_cast<float*>(cell_features.data()),
                                  {static_cast<int64_t>(n), static_cast<int64_t>(F)}, torch::kFloat);
  const auto l = model_.net->smaLogits(torch::nan_to_num(f, 0.0, 0.0, 0.0)).contiguous();
  return std::vector<float>(l.data_ptr<float>(), l.data_ptr<float>() + n * kSmaDirections);
}

namespace {

// OpenBLAS (Debian's BLAS for LibTorch's matrix products, libopenblas0-pthread) runs its own
// thread pool, sized from the cores it sees at start, which torch::set_num_threads does not
// reach. At inference it serves only small matrix products (the SMA head's MLP over the
// occupied cells), and its idle workers busy-wait after each product, taking a core from the
// KNN vote that follows (docs/network.md, "Thread count"): one thread, set once per process.
// Its setter is looked up at run time, so any other BLAS works unchanged.
void useOneBlasThread() {
  using SetThreads = void (*)(int);
  static const bool done = [] {
    const auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
    if (set) set(1);
    return true;
  }();
  (void)done;
}

}  // namespace

void NetBackend::setNumberOfThreads(int threads) {
  const int n = threads > 0 ? threads : availableCores();
  // LibTorch's count is process-wide; setting it is not free (OpenMP, MKL and pthreadpool are
  // told), so only when it changes.
  if (torch::get_num_threads() != n) torch::set_num_threads(n);
  useOneBlasThread();
}

std::unique_ptr<SemanticBackend> loadModel(const std::string& path) {
  const int classes = ClassConfig::loadDefault().numClasses();
  return std::make_unique<NetBackend>(readModel(path, classes), "smac-net: " + path);
}

void registerBackend() { registerSemanticBackendLoader(&loadModel); }

}  // namespace pcl_smac::net
