#pragma once
// The one place SmacNet applies BatchNorm, with a replacement for training over a group
// of processes (synchronised statistics, distributed.cpp) or for inference with each
// image's own statistics (net_backend.cpp). Without one: the module itself.
#include <torch/torch.h>

namespace pcl_smac::net::detail {

/// Replaces the BatchNorm of every ConvBnAct while it is installed: in training mode, and
/// also in eval mode when `in_eval` is set. Installed per thread (the thread that runs the
/// forward pass).
struct BatchNormOverride {
  torch::Tensor (*apply)(void* context, torch::nn::BatchNorm2dImpl& bn, const torch::Tensor& x) = nullptr;
  void* context = nullptr;
  bool in_eval = false;
};

/// Installs `o` (apply == nullptr: none) for this thread and returns the previous one.
BatchNormOverride setBatchNormOverride(BatchNormOverride o);

/// bn(x), or the installed replacement when it applies to bn's mode.
torch::Tensor batchNorm(torch::nn::BatchNorm2dImpl& bn, const torch::Tensor& x);

/// BatchNorm with the statistics of each image of the batch (per image and channel over its
/// pixels, biased variance) and bn's affine parameters and eps; bn's running statistics are
/// neither read nor updated. For a batch of one it is training-mode BatchNorm.
torch::Tensor perImageBatchNorm(void* context, torch::nn::BatchNorm2dImpl& bn, const torch::Tensor& x);

}  // namespace pcl_smac::net::detail
