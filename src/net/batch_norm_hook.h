#pragma once
// The one place SmacNet applies BatchNorm, with a replacement for training over a group
// of processes (synchronised statistics, distributed.cpp). Without one: the module itself.
#include <torch/torch.h>

namespace pcl_smac::net::detail {

/// Replaces the training-mode BatchNorm of every ConvBnAct while it is installed.
struct BatchNormOverride {
  torch::Tensor (*apply)(void* context, torch::nn::BatchNorm2dImpl& bn, const torch::Tensor& x) = nullptr;
  void* context = nullptr;
};

/// Installs `o` (apply == nullptr: none) and returns the previous one.
BatchNormOverride setBatchNormOverride(BatchNormOverride o);

/// bn(x), or the installed replacement when bn is in training mode.
torch::Tensor batchNorm(torch::nn::BatchNorm2dImpl& bn, const torch::Tensor& x);

}  // namespace pcl_smac::net::detail
