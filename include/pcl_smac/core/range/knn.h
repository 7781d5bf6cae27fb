#pragma once
/// \file knn.h
/// Back-projection of per-pixel labels to every point: the plain pixel lookup, and the
/// RangeNet++ KNN label transfer (range-weighted vote in an S x S window), see
/// docs/projection.md.

#include <cstdint>
#include <vector>

#include "pcl_smac/core/range/range_projection.h"

namespace pcl_smac {

/// Parameters of the KNN label transfer. Defaults: SalsaNext's (k 5, window 5,
/// sigma 1, cutoff 1 m). CENet uses k 7, window 7, sigma 1, cutoff 2.
struct KnnParams {
  int k = 5;
  int window = 5;       ///< S, odd.
  float sigma = 1.0f;
  float cutoff = 1.0f;  ///< Neighbours farther than this (in weighted range) do not vote.
  /// knnLabelTransfer runs knnLabelTransferReference instead: the baseline of comparisons
  /// such as `smac_score_model --reference`.
  bool reference = false;
};

/// Each point takes the label of its own pixel (the winner's label, which a point that
/// lost its pixel inherits); skipped points get 0.
std::vector<int> pixelLookupLabels(const RangeImage& image, const std::vector<int>& pixel_labels);

/// RangeNet++ KNN: for each point, the S x S window of ranges around its pixel (zero
/// padding, no wrap-around, empty pixels at infinite distance, the centre replaced by the
/// point's own range), distance |r_k - r_p| * (1 - G_k) with G a normalised Gaussian;
/// the k nearest within `cutoff` vote over classes 1..num_classes-1. A point with no vote
/// keeps its pixel's label (the reference returns class 1 there). Skipped points get 0.
/// Runs on `threads` threads (0 = every core). Gives the same labels as
/// knnLabelTransferReference, faster: the window is read from a padded copy of the image
/// without bounds tests, the k nearest are kept by insertion and the vote counts the k
/// labels instead of a vote per label (docs/projection.md).
std::vector<int> knnLabelTransfer(const RangeImage& image, const Cloud& cloud,
                                  const std::vector<int>& pixel_labels, int num_classes,
                                  const KnnParams& params = KnnParams(), int threads = 0);

/// The straightforward implementation of the same vote (a partial sort of the window's
/// candidates per point, a vote per label), the reference knnLabelTransfer is tested against.
std::vector<int> knnLabelTransferReference(const RangeImage& image, const Cloud& cloud,
                                           const std::vector<int>& pixel_labels, int num_classes,
                                           const KnnParams& params = KnnParams());

}  // namespace pcl_smac
