#pragma once
/// \file losses.h
/// The training losses of SMAC-Seg (paper eq. 6-9, section IV-B). Every function returns
/// a scalar tensor; a term with nothing to supervise (no thing pixel, a single instance)
/// returns 0 connected to the graph so that the total stays differentiable.

#include <vector>

#include <torch/torch.h>

namespace pcl_smac::net {

/// Weights of the six terms (paper: 1.0, 1.0, 5.0, 0.1, 0.1, 0.1).
struct LossWeights {
  double wce = 1.0, lovasz = 1.0, tv = 5.0, offset = 0.1, repel = 0.1, attract = 0.1;
};

/// Class weights for the weighted cross-entropy from class frequencies f_c:
/// w_c = (f_c + eps)^-power, normalised to mean 1 over the non-ignored classes;
/// ignored classes get 0. power 0.5 (1 / sqrt, the default) or 1 (RangeNet++'s and
/// SalsaNext's 1 / (f + 0.001)); see docs/network.md, "Losses".
std::vector<float> classWeightsFromFrequencies(const std::vector<double>& frequencies,
                                               const std::vector<int>& ignored, double eps = 1e-3,
                                               double power = 0.5);

/// Weighted cross-entropy. logits B x C x H x W, labels B x H x W (int64, 0 = ignored).
torch::Tensor weightedCrossEntropy(const torch::Tensor& logits, const torch::Tensor& labels,
                                   const torch::Tensor& class_weights);

/// Lovasz-softmax (Berman et al. 2018) over the labelled pixels, averaged over the classes
/// present in the labels (classes 1..C-1; label 0 ignored).
torch::Tensor lovaszSoftmax(const torch::Tensor& logits, const torch::Tensor& labels);

/// Lovasz extension gradient of the Jaccard loss for sorted ground truth (1-D float).
torch::Tensor lovaszGrad(const torch::Tensor& gt_sorted);

/// Total variation of the error map E = softmax(logits) - onehot(labels): the mean over
/// horizontally and vertically adjacent labelled pixel pairs of sum_c |E_u,c - E_v,c|.
/// It penalises predictions that change where the labels do not (and vice versa), after
/// the TV term of TornadoNet (Gerdzhev et al. 2021); see docs/network.md.
torch::Tensor totalVariation(const torch::Tensor& logits, const torch::Tensor& labels);

/// L2 offset regression: mean over `mask` pixels of |offset - target|^2.
/// offsets, target: B x 2 x H x W; mask: B x H x W bool.
torch::Tensor offsetL2(const torch::Tensor& offsets, const torch::Tensor& target, const torch::Tensor& mask);

/// Inputs of the SMA losses for one scan: attended cell positions and the instance of
/// each cell (0..I-1), plus the ground-truth centroids of the I instances.
struct SmaLossInput {
  torch::Tensor positions;     ///< n x 2 C_f
  torch::Tensor instance;      ///< n int64 in [0, I)
  torch::Tensor centroids;     ///< I x 2 ground-truth instance centroids
};

/// Centroid-aware repel loss (eq. 6-8) for one scan; 0 when fewer than two instances.
torch::Tensor repelLoss(const SmaLossInput& in);
/// Attract loss (eq. 9) for one scan; 0 when there is no cell.
torch::Tensor attractLoss(const SmaLossInput& in);

}  // namespace pcl_smac::net
