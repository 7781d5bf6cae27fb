#pragma once
/// \file training_data.h
/// From a labelled scan to network targets: augmentation of the cloud, range projection,
/// per-pixel targets (train id, instance, offset to the instance centroid), column crops,
/// and batching into channels_last tensors. Simulated and SemanticKITTI scans take the
/// same path once loaded.

#include <cstdint>
#include <random>
#include <vector>

#include <torch/torch.h>

#include "pcl_smac/core/cloud.h"
#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/range/range_projection.h"
#include "pcl_smac/net/image_tensors.h"

namespace pcl_smac::net {

/// A scan with one SemanticKITTI label per point (raw semantic | instance << 16).
struct LabeledScan {
  Cloud cloud;
  std::vector<std::uint32_t> labels;
};

/// Augmentation of a cloud before projection (defaults as commonly used on SemanticKITTI).
struct AugmentParams {
  bool rotate = true;          ///< uniform rotation about z
  bool flip = true;            ///< y -> -y with probability 0.5
  double scale_min = 0.95;     ///< uniform isotropic scale
  double scale_max = 1.05;
  double jitter_std = 0.01;    ///< Gaussian xyz jitter, metres
  /// Probability that a scan's remission is replaced by its mean remission (every point
  /// alike), so that the network also learns to read the classes from shape alone. 0 draws
  /// no number, so the other augmentations replay as without it.
  double remission_dropout = 0.0;
};

/// Returns an augmented copy of `scan` (labels unchanged). Deterministic for `rng`.
LabeledScan augment(const LabeledScan& scan, const AugmentParams& params, std::mt19937_64& rng);

/// Targets of one range image (or a crop of it), row-major H x W.
struct TrainingExample {
  int height = 0;
  int width = 0;
  std::vector<float> input;       ///< H*W*6, the RangeImage input channels
  std::vector<float> geometry;    ///< H*W*5: x, y, z, range (0 when empty), occupancy
  std::vector<std::int64_t> semantic;  ///< H*W train id, 0 = ignored or empty
  std::vector<std::int32_t> instance;  ///< H*W instance index 1..I of thing pixels, 0 none
  std::vector<float> offset;      ///< H*W*2 centroid - xy for instance pixels, else 0
  std::vector<float> centroids;   ///< I*2: xy centroid of instance k at (k-1)*2
  int instanceCount() const { return static_cast<int>(centroids.size() / 2); }
};

/// Builds the targets of a projected scan. An instance is a thing point with a non-zero
/// instance id, identified by its full 32-bit label (as the evaluator does); its
/// centroid is the mean xy of all its points in the cloud.
TrainingExample makeExample(const RangeImage& image, const LabeledScan& scan, const ClassConfig& classes);

/// Columns [col0, col0 + width) of an example; instances are renumbered to those present.
TrainingExample cropColumns(const TrainingExample& example, int col0, int width);

/// First column of a training crop of `width` columns. With probability `class_share` the
/// crop is centred (with a random shift of up to a quarter of the width) on a random pixel
/// of one class drawn uniformly from the classes present in the example (class-balanced
/// crops: a rare class is then seen as often as road); otherwise uniform over all valid
/// columns. `class_share` = 0 draws exactly one number from `rng`, as plain random crops do.
int chooseCropColumn(const TrainingExample& example, int width, double class_share, std::mt19937_64& rng);

/// A batch of examples of equal size as tensors (channels_last where 4-D).
struct Batch {
  torch::Tensor input;      ///< B x 6 x H x W
  torch::Tensor geometry;   ///< B x 5 x H x W
  torch::Tensor semantic;   ///< B x H x W int64
  torch::Tensor instance;   ///< B x H x W int64
  torch::Tensor offset;     ///< B x 2 x H x W
  std::vector<torch::Tensor> centroids;  ///< per item: I_b x 2
};

/// Throws pcl_smac::Error when the examples differ in size or the list is empty.
Batch collate(const std::vector<TrainingExample>& examples);

}  // namespace pcl_smac::net
