#include "batch_norm_hook.h"

namespace pcl_smac::net::detail {
namespace {
BatchNormOverride g_override;
}

BatchNormOverride setBatchNormOverride(BatchNormOverride o) {
  const BatchNormOverride previous = g_override;
  g_override = o;
  return previous;
}

torch::Tensor batchNorm(torch::nn::BatchNorm2dImpl& bn, const torch::Tensor& x) {
  if (g_override.apply && bn.is_training()) return g_override.apply(g_override.context, bn, x);
  return bn.forward(x);
}

}  // namespace pcl_smac::net::detail
