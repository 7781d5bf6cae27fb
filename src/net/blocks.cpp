#include "pcl_smac/net/blocks.h"

#include <cstdlib>

#include "pcl_smac/core/error.h"
#include "clsa_kernels.h"
#include "batch_norm_hook.h"

namespace pcl_smac::net {
namespace {
constexpr auto kChannelsLast = at::MemoryFormat::ChannelsLast;
constexpr double kClampMetres = 3.0;  // relative geometry beyond this is not "local"
}  // namespace

std::vector<std::pair<int, int>> neighbourhoodOffsets(NeighbourhoodShape shape, int kernel) {
  if (kernel < 1 || kernel % 2 == 0)
    throw Error("CLSA kernel size must be odd and positive, got " + std::to_string(kernel));
  const int h = kernel / 2;
  std::vector<std::pair<int, int>> offsets{{0, 0}};
  for (int i = -h; i <= h; ++i)
    for (int j = -h; j <= h; ++j) {
      if (i == 0 && j == 0) continue;
      bool keep = false;
      switch (shape) {
        case NeighbourhoodShape::Cross: keep = (i == 0 || j == 0); break;
        case NeighbourhoodShape::Diamond: keep = std::abs(i) + std::abs(j) <= h; break;
        case NeighbourhoodShape::Square: keep = true; break;
        case NeighbourhoodShape::SquareDilated: keep = true; break;
      }
      if (!keep) continue;
      const int d = shape == NeighbourhoodShape::SquareDilated ? 2 : 1;
      offsets.emplace_back(i * d, j * d);
    }
  return offsets;
}

torch::Tensor resizeTo(const torch::Tensor& x, int64_t height, int64_t width) {
  namespace F = torch::nn::functional;
  auto y = F::interpolate(x, F::InterpolateFuncOptions()
                                 .size(std::vector<int64_t>{height, width})
                                 .mode(torch::kBilinear)
                                 .align_corners(false));
  return y.contiguous(kChannelsLast);
}

// ---------------------------------------------------------------------------------------
ConvBnActImpl::ConvBnActImpl(int in, int out, int kernel, int stride, int dilation, bool relu)
    : relu_(relu), stride_(stride), padding_(dilation * (kernel / 2)), dilation_(dilation) {
  conv_ = register_module("conv", torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, kernel)
                                                        .stride(stride)
                                                        .padding(dilation * (kernel / 2))
                                                        .dilation(dilation)
                                                        .bias(false)));
  bn_ = register_module("bn", torch::nn::BatchNorm2d(out));
}

torch::Tensor ConvBnActImpl::forward(const torch::Tensor& x) {
  if (folded_weight_.defined() && !is_training() && !torch::GradMode::is_enabled()) {
    // Two-element stride, padding and dilation (the same convolution as one element each):
    // the form LibTorch's profiler needs to count the convolution's FLOPs (bench_network).
    auto y = torch::conv2d(x.contiguous(kChannelsLast), folded_weight_, folded_bias_, {stride_, stride_},
                           {padding_, padding_}, {dilation_, dilation_});
    return relu_ ? torch::relu_(y) : y;
  }
  auto y = detail::batchNorm(*bn_, conv_(x.contiguous(kChannelsLast)));
  return relu_ ? torch::relu(y) : y;
}

torch::Tensor ConvBnActImpl::forwardConcatenated(const std::vector<torch::Tensor>& parts) {
  if (!folded_weight_.defined() || is_training() || torch::GradMode::is_enabled()) {
    std::vector<torch::Tensor> cl;
    cl.reserve(parts.size());
    for (const auto& p : parts) cl.push_back(p.contiguous(kChannelsLast));
    return forward(torch::cat(cl, 1));
  }
  // A concatenation of channels_last tensors is a strided interleaving copy that costs
  // about as much as the convolution it feeds; the convolutions of the parts cost the same
  // multiply-adds as the one of the whole (docs/network.md, "Concatenations").
  int64_t channels = 0;
  for (const auto& p : parts) channels += p.size(1);
  if (channels != folded_weight_.size(1))
    throw Error("ConvBnAct: the parts have " + std::to_string(channels) + " channels, the convolution takes " +
                std::to_string(folded_weight_.size(1)));
  torch::Tensor y;
  int64_t first = 0;
  for (const auto& p : parts) {
    const int64_t c = p.size(1);
    const auto w = folded_weight_.narrow(1, first, c).contiguous(kChannelsLast);
    first += c;
    auto part = torch::conv2d(p.contiguous(kChannelsLast), w, y.defined() ? torch::Tensor() : folded_bias_,
                              {stride_, stride_}, {padding_, padding_}, {dilation_, dilation_});
    y = y.defined() ? y.add_(part) : part;
  }
  return relu_ ? torch::relu_(y) : y;
}

void ConvBnActImpl::foldBatchNorm() {
  torch::NoGradGuard no_grad;
  const auto scale = bn_->weight / torch::sqrt(bn_->running_var + bn_->options.eps());
  folded_weight_ = (conv_->weight * scale.view({-1, 1, 1, 1})).contiguous(kChannelsLast);
  folded_bias_ = (bn_->bias - bn_->running_mean * scale).contiguous();
}

void ConvBnActImpl::unfoldBatchNorm() {
  folded_weight_ = torch::Tensor();
  folded_bias_ = torch::Tensor();
}

int foldBatchNorm(torch::nn::Module& module) {
  int n = 0;
  for (const auto& m : module.modules())
    if (auto c = std::dynamic_pointer_cast<ConvBnActImpl>(m)) {
      c->foldBatchNorm();
      ++n;
    }
  return n;
}

// ---------------------------------------------------------------------------------------
torch::Tensor relativeGeometry(const torch::Tensor& gp, int pad, int height, int width,
                               std::pair<int, int> offset) {
  using torch::indexing::Slice;
  const auto centre = gp.index({Slice(), Slice(), Slice(pad, pad + height), Slice(pad, pad + width)});
  const auto neigh = gp.index({Slice(), Slice(), Slice(pad + offset.first, pad + offset.first + height),
                               Slice(pad + offset.second, pad + offset.second + width)});
  const auto occ_c = centre.narrow(1, 4, 1);
  const auto occ_n = neigh.narrow(1, 4, 1);
  const auto delta = ((neigh.narrow(1, 0, 4) - centre.narrow(1, 0, 4)) * (occ_c * occ_n))
                         .clamp(-kClampMetres, kClampMetres);
  return torch::cat({delta, occ_n}, 1).contiguous(kChannelsLast);
}

ClsaConvImpl::ClsaConvImpl(int in, int out, NeighbourhoodShape shape, int kernel, int hidden)
    : offsets_(neighbourhoodOffsets(shape, kernel)) {
  pad_ = 0;
  for (const auto& o : offsets_) pad_ = std::max({pad_, std::abs(o.first), std::abs(o.second)});
  mlp_ = register_module(
      "mlp", torch::nn::Sequential(
                 torch::nn::Conv2d(torch::nn::Conv2dOptions(kGeometryChannels, hidden, 1)),
                 torch::nn::ReLU(),
                 torch::nn::Conv2d(torch::nn::Conv2dOptions(hidden, hidden, 1)),
                 torch::nn::ReLU(),
                 torch::nn::Conv2d(torch::nn::Conv2dOptions(hidden, in, 1))));
  mix_ = register_module("mix", ConvBnAct(in, out, 1));
}

std::vector<torch::Tensor> ClsaConvImpl::logits(const torch::Tensor& geometry) {
  const int H = static_cast<int>(geometry.size(2));
  const int W = static_cast<int>(geometry.size(3));
  const auto gp = torch::constant_pad_nd(geometry, {pad_, pad_, pad_, pad_}, 0.0);
  // All neighbours in one MLP call (stacked along the batch), then split again.
  std::vector<torch::Tensor> rel;
  rel.reserve(offsets_.size());
  for (const auto& o : offsets_) rel.push_back(relativeGeometry(gp, pad_, H, W, o));
  const auto all = mlp_->forward(torch::cat(rel, 0).contiguous(kChannelsLast));
  return all.chunk(static_cast<int64_t>(offsets_.size()), 0);
}

torch::Tensor ClsaConvImpl::attention(const torch::Tensor& geometry) {
  return torch::softmax(torch::stack(logits(geometry), 0), 0);
}

torch::Tensor ClsaConvImpl::forward(const torch::Tensor& x, const torch::Tensor& geometry) {
  if (torch::GradMode::is_enabled() || x.scalar_type() != torch::kFloat || geometry.scalar_type() != torch::kFloat ||
      !x.device().is_cpu() || !geometry.device().is_cpu())
    return forwardOps(x, geometry);
  // The convolutions of mlp_ as the constructor builds it: conv, ReLU, conv, ReLU, conv.
  const auto conv = [&](std::size_t index) { return mlp_->ptr<torch::nn::Conv2dImpl>(index); };
  detail::ClsaMlpWeights w;
  w.w0 = conv(0)->weight.flatten(1);
  w.b0 = conv(0)->bias;
  w.w1 = conv(2)->weight.flatten(1);
  w.b1 = conv(2)->bias;
  w.w2 = conv(4)->weight.flatten(1);
  w.b2 = conv(4)->bias;
  return mix_(detail::clsaAttendFused(x, geometry, w, offsets_, kClampMetres));
}

torch::Tensor ClsaConvImpl::forwardOps(const torch::Tensor& x, const torch::Tensor& geometry) {
  using torch::indexing::Slice;
  const int H = static_cast<int>(x.size(2));
  const int W = static_cast<int>(x.size(3));
  auto l = logits(geometry);
  // Softmax over the neighbourhood, per channel and pixel, fused with the aggregation.
  auto m = l[0];
  for (std::size_t i = 1; i < l.size(); ++i) m = torch::maximum(m, l[i]);
  m = m.detach();
  const auto xp = torch::constant_pad_nd(x, {pad_, pad_, pad_, pad_}, 0.0);
  torch::Tensor num, den;
  for (std::size_t i = 0; i < l.size(); ++i) {
    const auto e = torch::exp(l[i] - m);
    const auto& o = offsets_[i];
    const auto xi = xp.index({Slice(), Slice(), Slice(pad_ + o.first, pad_ + o.first + H),
                              Slice(pad_ + o.second, pad_ + o.second + W)});
    num = i == 0 ? e * xi : num + e * xi;
    den = i == 0 ? e : den + e;
  }
  return mix_(num / den);
}

ClsaBlockImpl::ClsaBlockImpl(int in, int out, const NetConfig& config) {
  conv1_ = register_module("conv1", ConvBnAct(in, out, 3));
  for (int i = 0; i < config.clsa_layers; ++i)
    clsa_.push_back(register_module("clsa" + std::to_string(i),
                                    ClsaConv(out, out, config.clsa_shape, config.clsa_kernel,
                                             config.clsa_hidden)));
}

torch::Tensor ClsaBlockImpl::forward(const torch::Tensor& x, const torch::Tensor& geometry) {
  auto y = conv1_(x);
  auto z = y;
  for (auto& c : clsa_) z = c(z, geometry);
  return clsa_.empty() ? y : y + z;
}

// ---------------------------------------------------------------------------------------
namespace {
torch::nn::Sequential branch(int in, int out, int depth, int dilation) {
  torch::nn::Sequential s;
  for (int d = 0; d < depth; ++d) s->push_back(ConvBnAct(d == 0 ? in : out, out, 3, 1, dilation));
  return s;
}
}  // namespace

CrossBlockImpl::CrossBlockImpl(int in, int out, int depth) {
  const int half = std::max(1, out / 2);
  down_ = register_module("down", ConvBnAct(in, out, 3, 2));
  fine_ = register_module("fine", branch(out, half, depth, 1));
  dilated_ = register_module("dilated", branch(out, half, depth, 2));
  low_ = register_module("low", branch(out, half, depth, 1));
  low_to_high_ = register_module("low_to_high", ConvBnAct(half, half, 1, 1, 1, false));
  high_to_low_ = register_module("high_to_low", ConvBnAct(half, half, 1, 1, 1, false));
  reduce_ = register_module("reduce", ConvBnAct(3 * half, out, 1));
}

torch::Tensor CrossBlockImpl::forward(const torch::Tensor& input) {
  const auto x = down_(input);
  const int64_t H = x.size(2), W = x.size(3);
  auto b1 = fine_->forward(x);
  auto b2 = dilated_->forward(x);
  auto b3 = low_->forward(torch::avg_pool2d(x, {2, 2}, {2, 2}, {0, 0}, true).contiguous(kChannelsLast));
  // Bilateral fusion across the two resolutions.
  const auto up = resizeTo(low_to_high_(b3), H, W);
  const auto down = torch::avg_pool2d(high_to_low_(b1 + b2), {2, 2}, {2, 2}, {0, 0}, true);
  const auto f1 = torch::relu(b1 + up);
  const auto f2 = torch::relu(b2 + up);
  const auto f3 = resizeTo(torch::relu(b3 + down.contiguous(kChannelsLast)), H, W);
  return reduce_->forwardConcatenated({f1, f2, f3}) + x;
}

// ---------------------------------------------------------------------------------------
BottleneckImpl::BottleneckImpl(int channels) {
  const int mid = std::max(1, channels / 4);
  reduce_ = register_module("reduce", ConvBnAct(channels, mid, 1));
  conv_ = register_module("conv", ConvBnAct(mid, mid, 3));
  expand_ = register_module("expand", ConvBnAct(mid, channels, 1, 1, 1, false));
}

torch::Tensor BottleneckImpl::forward(const torch::Tensor& x) {
  return torch::relu(expand_(conv_(reduce_(x))) + x);
}

UpBlockImpl::UpBlockImpl(int in, int skip, int out) {
  conv_ = register_module("conv", ConvBnAct(in + skip, out, 3));
}

torch::Tensor UpBlockImpl::forward(const torch::Tensor& x, const torch::Tensor& skip) {
  const auto up = resizeTo(x, skip.size(2), skip.size(3));
  return conv_->forwardConcatenated({up, skip});
}

}  // namespace pcl_smac::net
