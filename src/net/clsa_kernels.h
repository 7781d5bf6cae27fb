#pragma once
/// \file clsa_kernels.h
/// Fused CPU kernels of ClsaConv's forward pass without autograd (inference and
/// validation). The differentiable path (ClsaConvImpl::forwardOps) builds the same values
/// from about 10 LibTorch operations per neighbour, each one pass over a
/// C x H x W tensor; these kernels make one pass each. See docs/network.md, "Speed".

#include <utility>
#include <vector>

#include <torch/torch.h>

namespace pcl_smac::net::detail {

/// The relative geometry of every neighbour, stacked along the batch in the order of
/// `offsets`: (N*B) x 5 x H x W, channels_last; equal to
/// cat({relativeGeometry(pad(geometry), ..., offsets[i]) for i}, 0). `geometry`: B x 5 x H x W float.
torch::Tensor stackedRelativeGeometry(const torch::Tensor& geometry, const std::vector<std::pair<int, int>>& offsets,
                                      float clamp_metres);

/// out[b,c,h,w] = sum_i softmax_i(logits[i*B+b,c,h,w]) * x[b,c,h+di,w+dj] (x zero outside the
/// image), the attention and aggregation of eq. 3. x: B x C x H x W float; logits:
/// (N*B) x C x H x W float. Returns B x C x H x W, channels_last.
torch::Tensor attendNeighbourhood(const torch::Tensor& x, const torch::Tensor& logits,
                                  const std::vector<std::pair<int, int>>& offsets);

}  // namespace pcl_smac::net::detail
