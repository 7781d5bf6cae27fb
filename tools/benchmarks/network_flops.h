#pragma once
// Floating-point operations of one SmacNet forward pass, block by block, for bench_network's
// FLOP table (docs/network.md, "Where the time goes").
#include <string>
#include <vector>

#include <torch/torch.h>

#include "pcl_smac/net/smac_net.h"

namespace bench_flops {

/// FLOPs of one block of the forward pass (a multiply-add counts 2).
struct BlockFlops {
  std::string block;
  double profiled = 0;  ///< convolutions, matrix products and element-wise add / mul, as LibTorch's profiler counts them
  double clsa = 0;      ///< the fused CLSA kernels (weight MLP, softmax, aggregation), counted from their shapes
  double total() const { return profiled + clsa; }
};

/// Runs one forward pass of `net` (no gradients) and counts its FLOPs per block, in the
/// order the blocks run.
std::vector<BlockFlops> countForwardFlops(pcl_smac::net::SmacNet& net, const torch::Tensor& input,
                                          const torch::Tensor& geometry);

/// FLOPs of one fused CLSA convolution's attention at `pixels` pixels: per pixel and
/// neighbour the weight MLP (5 -> hidden -> hidden -> C), then per channel the softmax
/// (max, subtract, exp, sum: 4) and the weighted sum (2), and one division per channel.
double clsaAttendFlops(int neighbours, int hidden, int channels, double pixels);

}  // namespace bench_flops
