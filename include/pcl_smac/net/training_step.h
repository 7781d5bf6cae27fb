#pragma once
/// \file training_step.h
/// One forward pass of SmacNet on a batch with all six losses (paper eq. 10), SMA run on
/// the ground-truth thing pixels shifted by the predicted offsets (as in training).

#include <functional>

#include <torch/torch.h>

#include "pcl_smac/net/losses.h"
#include "pcl_smac/net/sma_torch.h"
#include "pcl_smac/net/smac_net.h"
#include "pcl_smac/net/training_data.h"

namespace pcl_smac::net {

/// The loss terms of one batch (scalars) and their weighted sum.
struct LossTerms {
  torch::Tensor total, wce, lovasz, tv, offset, repel, attract;
};

/// Differentiable SMA on the thing pixels of a batch (ground-truth instance > 0):
/// returns the SMA loss inputs of each batch item (cells with their majority instance).
std::vector<SmaLossInput> smaOnThings(SmacNet& net, const NetOutput& out, const Batch& batch,
                                      const SmaParams& sma);

/// Called after each phase of computeLosses with its name: "forward", "wce", "lovasz",
/// "tv", "offset", "sma", "repel_attract" (bench_training times them).
using LossPhaseObserver = std::function<void(const char* phase)>;

/// Forward + all losses. `class_weights` has num_classes entries.
LossTerms computeLosses(SmacNet& net, const Batch& batch, const torch::Tensor& class_weights,
                        const LossWeights& weights, const SmaParams& sma, const LossPhaseObserver& after = {});

}  // namespace pcl_smac::net
