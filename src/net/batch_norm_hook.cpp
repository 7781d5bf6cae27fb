#include "batch_norm_hook.h"

namespace pcl_smac::net::detail {
namespace {
thread_local BatchNormOverride t_override;
}

BatchNormOverride setBatchNormOverride(BatchNormOverride o) {
  const BatchNormOverride previous = t_override;
  t_override = o;
  return previous;
}

torch::Tensor batchNorm(torch::nn::BatchNorm2dImpl& bn, const torch::Tensor& x) {
  if (t_override.apply && (bn.is_training() || t_override.in_eval))
    return t_override.apply(t_override.context, bn, x);
  return bn.forward(x);
}

torch::Tensor perImageBatchNorm(void*, torch::nn::BatchNorm2dImpl& bn, const torch::Tensor& x) {
  // Instance normalisation is exactly this: statistics per (image, channel) over H x W.
  return torch::instance_norm(x, bn.weight, bn.bias, /*running_mean=*/{}, /*running_var=*/{},
                              /*use_input_stats=*/true, /*momentum=*/0.0, bn.options.eps(),
                              /*cudnn_enabled=*/false);
}

}  // namespace pcl_smac::net::detail
