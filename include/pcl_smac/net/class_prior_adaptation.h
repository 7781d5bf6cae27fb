#pragma once
/// \file class_prior_adaptation.h
/// Label-shift adaptation of a model file: the network's class logits on the occupied
/// pixels of range images, and the semantic head's bias moved by per-class offsets
/// (pcl_smac/core/pipeline/class_prior_shift.h estimates them).

#include <cstdint>
#include <vector>

#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/pipeline/class_prior_shift.h"
#include "pcl_smac/core/range/range_projection.h"
#include "pcl_smac/net/model_io.h"
#include "pcl_smac/net/smac_net.h"

namespace pcl_smac::net {

/// The class logits of `net` (eval mode, no gradient) at every occupied pixel of `images`,
/// image after image, pixels in row-major order. The images are fed as `info`'s remission
/// input says; with two passes (per-pixel and flattened) a row holds the logarithm of the
/// two passes' mean probabilities, which softmax maps back to that mean.
ClassLogits occupiedPixelLogits(SmacNet& net, const std::vector<RangeImage>& images, const ModelInfo& info);

/// The train id of every occupied pixel of `image` (its winning point's label through
/// `classes`' learning map; -1 for the ignored class 0 and for raw ids outside the map), in
/// the order of occupiedPixelLogits. `labels` holds one raw SemanticKITTI label per point
/// of the projected cloud. Throws pcl_smac::Error when a pixel's point has no label.
std::vector<int> occupiedPixelTrainIds(const RangeImage& image, const std::vector<std::uint32_t>& labels,
                                       const ClassConfig& classes);

/// Adds `offsets` (one per class) to the bias of the semantic head. Throws pcl_smac::Error
/// when their number is not the head's class count.
void addClassLogitOffsets(SmacNet& net, const std::vector<float>& offsets);

}  // namespace pcl_smac::net
