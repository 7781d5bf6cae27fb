#include "pcl_smac/net/smac_net.h"

#include <chrono>

#include "pcl_smac/core/bev/sma_windows.h"

namespace pcl_smac::net {
namespace {
constexpr auto kChannelsLast = at::MemoryFormat::ChannelsLast;
}

SmacNetImpl::SmacNetImpl(const NetConfig& config) : config_(config) {
  config_.validate();
  const int w = config.base_width;
  const int d = config.cross_depth;
  clsa_ = register_module("clsa", ClsaBlock(6, w, config));
  cross1_ = register_module("cross1", CrossBlock(w, 2 * w, d));
  cross2_ = register_module("cross2", CrossBlock(2 * w, 4 * w, d));
  cross3_ = register_module("cross3", CrossBlock(4 * w, 4 * w, d));
  bottleneck_ = register_module("bottleneck", Bottleneck(4 * w));
  sem_up3_ = register_module("sem_up3", UpBlock(4 * w, 4 * w, 2 * w));
  sem_up2_ = register_module("sem_up2", UpBlock(2 * w, 2 * w, w));
  sem_up1_ = register_module("sem_up1", UpBlock(w, w, w));
  ins_up3_ = register_module("ins_up3", UpBlock(4 * w, 4 * w, 2 * w));
  ins_up2_ = register_module("ins_up2", UpBlock(2 * w, 2 * w, w));
  ins_up1_ = register_module("ins_up1", UpBlock(w, w, w));
  sem_head_ = register_module("sem_head", torch::nn::Conv2d(torch::nn::Conv2dOptions(w, config.num_classes, 1)));
  offset_head_ = register_module("offset_head", torch::nn::Conv2d(torch::nn::Conv2dOptions(w, 2, 1)));
  sma_mlp_ = register_module("sma_mlp", torch::nn::Sequential(
                                            torch::nn::Linear(config.featureDim(), config.sma_hidden),
                                            torch::nn::ReLU(),
                                            torch::nn::Linear(config.sma_hidden, kSmaDirections)));
  // Start SMA at equal weights (zero logits): the attention only departs from the plain
  // mean of the five centres of mass once the losses ask for it.
  auto last = sma_mlp_->ptr<torch::nn::LinearImpl>(2);
  torch::NoGradGuard no_grad;
  last->weight.zero_();
  last->bias.zero_();
}

NetOutput SmacNetImpl::forward(const torch::Tensor& input, const torch::Tensor& geometry) {
  return forward(input, geometry, BlockObserver());
}

NetOutput SmacNetImpl::forward(const torch::Tensor& input_raw, const torch::Tensor& geometry_raw,
                               const BlockObserver& observe) {
  const int64_t H = input_raw.size(2), W = input_raw.size(3);
  // Pad to multiples of 8 so the three down-samplings are exact.
  const int64_t ph = (8 - H % 8) % 8, pw = (8 - W % 8) % 8;
  auto input = input_raw, geometry = geometry_raw;
  if (ph || pw) {
    input = torch::constant_pad_nd(input, {0, pw, 0, ph}, 0.0);
    geometry = torch::constant_pad_nd(geometry, {0, pw, 0, ph}, 0.0);
  }
  input = input.contiguous(kChannelsLast);
  geometry = geometry.contiguous(kChannelsLast);
  // Runs one block, reporting it when observed.
  const auto run = [&observe](const char* name, const torch::Tensor& in, const auto& block) -> torch::Tensor {
    if (!observe) return block();
    const auto t0 = std::chrono::steady_clock::now();
    torch::Tensor y = block();
    observe(name, in, y, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    return y;
  };
  const auto e0 = run("clsa", input, [&] { return clsa_(input, geometry); });
  const auto e1 = run("cross1", e0, [&] { return cross1_(e0); });
  const auto e2 = run("cross2", e1, [&] { return cross2_(e1); });
  const auto c3 = run("cross3", e2, [&] { return cross3_(e2); });
  const auto e3 = run("bottleneck", c3, [&] { return bottleneck_(c3); });
  const auto s3 = run("sem_up3", e3, [&] { return sem_up3_(e3, e2); });
  const auto s2 = run("sem_up2", s3, [&] { return sem_up2_(s3, e1); });
  const auto s = run("sem_up1", s2, [&] { return sem_up1_(s2, e0); });
  const auto f3 = run("ins_up3", e3, [&] { return ins_up3_(e3, e2); });
  const auto f2 = run("ins_up2", f3, [&] { return ins_up2_(f3, e1); });
  const auto f = run("ins_up1", f2, [&] { return ins_up1_(f2, e0); });
  NetOutput out;
  out.logits = run("sem_head", s, [&] { return sem_head_(s); });
  out.offsets = run("offset_head", f, [&] { return offset_head_(f); });
  out.features = f;
  if (ph || pw) {
    using torch::indexing::Slice;
    const auto crop = [&](const torch::Tensor& t) {
      return t.index({Slice(), Slice(), Slice(0, H), Slice(0, W)});
    };
    out.logits = crop(out.logits);
    out.offsets = crop(out.offsets);
    out.features = crop(out.features);
  }
  return out;
}

torch::Tensor SmacNetImpl::smaLogits(const torch::Tensor& cell_features) {
  return sma_mlp_->forward(cell_features);
}

int64_t parameterCount(torch::nn::Module& module) {
  int64_t n = 0;
  for (const auto& p : module.parameters()) n += p.numel();
  return n;
}

}  // namespace pcl_smac::net
