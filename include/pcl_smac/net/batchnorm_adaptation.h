#pragma once
/// \file batchnorm_adaptation.h
/// AdaBN (Li et al., "Revisiting Batch Normalization for Practical Domain Adaptation"):
/// the BatchNorm statistics of a trained network re-estimated on unlabelled scans of the
/// target domain, with no training step.

#include <vector>

#include "pcl_smac/core/range/range_projection.h"
#include "pcl_smac/net/model_io.h"
#include "pcl_smac/net/smac_net.h"

namespace pcl_smac::net {

/// Replaces the running mean and variance of every BatchNorm layer of `net` by their
/// cumulative averages over `images` (one forward pass each, no gradient), then leaves the
/// network in eval mode with its layers' momentum as before. The images are fed as `info`'s
/// remission input says (per-pixel, flattened, or one pass of each), so the statistics are
/// those of the inputs the network sees at inference. Throws pcl_smac::Error when `images`
/// is empty.
void adaptBatchNorm(SmacNet& net, const std::vector<RangeImage>& images, const ModelInfo& info);

}  // namespace pcl_smac::net
