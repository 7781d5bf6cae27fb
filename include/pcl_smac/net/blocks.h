#pragma once
/// \file blocks.h
/// Building blocks of SmacNet (paper section III-A): convolution + BatchNorm + ReLU, the
/// CLSA convolution and block, the Cross block, the residual bottleneck and a decoder
/// up-sampling stage. Every block keeps its tensors in channels_last memory format
/// (oneDNN's CPU convolutions are much faster that way; docs/network.md).

#include <utility>
#include <vector>

#include <torch/torch.h>

#include "pcl_smac/net/net_config.h"

namespace pcl_smac::net {

/// Offsets (drow, dcol) of a CLSA neighbourhood of size K, centre first.
/// Cross: (i,0) and (0,i), |i| <= K/2 (2K-1 offsets, the paper's N^2(K)); Diamond:
/// |i|+|j| <= K/2; Square: K x K; SquareDilated: K x K with dilation 2.
std::vector<std::pair<int, int>> neighbourhoodOffsets(NeighbourhoodShape shape, int kernel);

/// Conv2d (no bias) + BatchNorm + optional ReLU.
class ConvBnActImpl : public torch::nn::Module {
 public:
  ConvBnActImpl(int in, int out, int kernel, int stride = 1, int dilation = 1, bool relu = true);
  torch::Tensor forward(const torch::Tensor& x);
  /// forward() of the parts concatenated along the channels. Folded (inference), it is the
  /// sum of one convolution per part with that part's slice of the weights, so the
  /// concatenated tensor is never built; otherwise it concatenates and calls forward().
  torch::Tensor forwardConcatenated(const std::vector<torch::Tensor>& parts);
  /// Folds the BatchNorm's running statistics and affine parameters into a copy of the
  /// convolution's weights and a bias (channels_last), used by forward() in eval mode
  /// without gradients only; training and eval with gradients keep the two layers. The copy
  /// is not a parameter (never saved, never trained): call it again after the weights or the
  /// statistics change, or unfoldBatchNorm() to drop it.
  void foldBatchNorm();
  void unfoldBatchNorm();
  bool folded() const { return folded_weight_.defined(); }

 private:
  torch::nn::Conv2d conv_{nullptr};
  torch::nn::BatchNorm2d bn_{nullptr};
  bool relu_;
  int stride_, padding_, dilation_;
  torch::Tensor folded_weight_, folded_bias_;
};
TORCH_MODULE(ConvBnAct);

/// foldBatchNorm() on every ConvBnAct of `module` (inference: NetBackend does it at load);
/// returns how many were folded.
int foldBatchNorm(torch::nn::Module& module);

/// The number of geometry channels CLSA reads per pixel: x, y, z, range, occupancy.
constexpr int kGeometryChannels = 5;

/// CLSA convolution (eq. 2-3), factorised: a 3-layer MLP w(.) maps the relative geometry
/// of each neighbour (dx, dy, dz, drange masked to pairs of occupied pixels, clamped to
/// +-clamp metres, and the neighbour's occupancy) to one logit per input channel; a
/// softmax over the neighbourhood gives per-channel spatial attention; the attended sum
/// of the neighbours' features is then mixed by a shared 1x1 convolution (+BN+ReLU).
/// This equals eq. 2 with W~_u[i] = M * diag(a_u[i]), a rank-structured kernel that never
/// materialises the (2K-1) x Nout x Nin x H x W tensor.
class ClsaConvImpl : public torch::nn::Module {
 public:
  ClsaConvImpl(int in, int out, NeighbourhoodShape shape, int kernel, int hidden);
  /// x: B x in x H x W; geometry: B x 5 x H x W (raw metres). Returns B x out x H x W.
  /// With gradients enabled this is forwardOps(); without (inference, validation) one fused
  /// CPU kernel computes the same values row by row (docs/network.md, CLSA convolution).
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& geometry);
  /// The differentiable path: LibTorch operations, one per neighbour and step.
  torch::Tensor forwardOps(const torch::Tensor& x, const torch::Tensor& geometry);
  /// The attention weights (n x B x in x H x W, summing to 1 over n), for tests.
  torch::Tensor attention(const torch::Tensor& geometry);
  const std::vector<std::pair<int, int>>& offsets() const { return offsets_; }

 private:
  std::vector<torch::Tensor> logits(const torch::Tensor& geometry);
  std::vector<std::pair<int, int>> offsets_;
  int pad_ = 1;
  torch::nn::Sequential mlp_{nullptr};
  ConvBnAct mix_{nullptr};
};
TORCH_MODULE(ClsaConv);

/// Relative geometry of neighbour `offset` (B x 5 x H x W), see ClsaConv.
torch::Tensor relativeGeometry(const torch::Tensor& geometry_padded, int pad, int height, int width,
                               std::pair<int, int> offset);

/// CLSA block (after TornadoNet's diamond block, whose second half the paper replaces by
/// CLSA convolutions): a regular 3x3 convolution, then `clsa_layers` CLSA convolutions
/// with a residual connection. Full resolution.
class ClsaBlockImpl : public torch::nn::Module {
 public:
  ClsaBlockImpl(int in, int out, const NetConfig& config);
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& geometry);

 private:
  ConvBnAct conv1_{nullptr};
  std::vector<ClsaConv> clsa_;
};
TORCH_MODULE(ClsaBlock);

/// Cross block: a strided 3x3 convolution down to the block's resolution, then three
/// branches with different receptive fields (3x3; 3x3 dilated 2; 3x3 at half resolution),
/// bilateral fusion (each full-resolution branch receives the up-sampled low-resolution
/// branch, the low-resolution branch receives the pooled full-resolution branches),
/// concatenation and a reducing 1x1 convolution, plus a residual connection.
class CrossBlockImpl : public torch::nn::Module {
 public:
  CrossBlockImpl(int in, int out, int depth);
  torch::Tensor forward(const torch::Tensor& x);

 private:
  ConvBnAct down_{nullptr};
  torch::nn::Sequential fine_{nullptr}, dilated_{nullptr}, low_{nullptr};
  ConvBnAct low_to_high_{nullptr}, high_to_low_{nullptr}, reduce_{nullptr};
};
TORCH_MODULE(CrossBlock);

/// Residual bottleneck: 1x1 reduce (c/4), 3x3, 1x1 expand, plus identity, ReLU.
class BottleneckImpl : public torch::nn::Module {
 public:
  explicit BottleneckImpl(int channels);
  torch::Tensor forward(const torch::Tensor& x);

 private:
  ConvBnAct reduce_{nullptr}, conv_{nullptr}, expand_{nullptr};
};
TORCH_MODULE(Bottleneck);

/// Decoder stage: bilinear up-sampling to the skip's size, concatenation with the skip,
/// one 3x3 convolution (one, not two: at full resolution each is dear; docs/network.md).
class UpBlockImpl : public torch::nn::Module {
 public:
  UpBlockImpl(int in, int skip, int out);
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& skip);

 private:
  ConvBnAct conv_{nullptr};
};
TORCH_MODULE(UpBlock);

/// Bilinear resize of a channels_last tensor to (height, width), result channels_last.
torch::Tensor resizeTo(const torch::Tensor& x, int64_t height, int64_t width);

}  // namespace pcl_smac::net
