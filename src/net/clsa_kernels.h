#pragma once
/// \file clsa_kernels.h
/// The fused CPU kernel of ClsaConv's forward pass without autograd (inference and
/// validation). The differentiable path (ClsaConvImpl::forwardOps) builds the same values
/// from about 10 LibTorch operations per neighbour, each a pass over a C x H x W tensor,
/// and materialises every neighbour's logits; this kernel keeps one image row in cache
/// from the geometry to the attended features. See docs/network.md, "Speed".

#include <utility>
#include <vector>

#include <torch/torch.h>

namespace pcl_smac::net::detail {

/// The CLSA weight MLP (5 -> hidden -> hidden -> C, ReLU between) as plain matrices:
/// w0 hidden x 5, w1 hidden x hidden, w2 C x hidden, biases of the output sizes.
struct ClsaMlpWeights {
  torch::Tensor w0, b0, w1, b1, w2, b2;
};

/// Everything of ClsaConv before the channel mixing, in one pass per image row: relative
/// geometry, the MLP, the softmax over the neighbourhood and the aggregation; the
/// logits never leave a per-thread row buffer. Equal, to float rounding, to what
/// ClsaConvImpl::forwardOps computes before its channel mixing (tested in test_blocks).
/// x: B x C x H x W float; geometry: B x 5 x H x W float; returns B x C x H x W (NCHW).
torch::Tensor clsaAttendFused(const torch::Tensor& x, const torch::Tensor& geometry, const ClsaMlpWeights& mlp,
                              const std::vector<std::pair<int, int>>& offsets, float clamp_metres);

}  // namespace pcl_smac::net::detail
