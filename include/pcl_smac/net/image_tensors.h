#pragma once
/// \file image_tensors.h
/// A projected range image as the network's input tensors: the six input channels and the
/// five geometry channels (x, y, z, range, occupancy), channels_last. Inference and training
/// both start here.

#include <utility>
#include <vector>

#include <torch/torch.h>

#include "pcl_smac/core/range/range_projection.h"

namespace pcl_smac::net {

/// The geometry channels of a range image, H*W*5 row-major: x, y, z, range (0 when the pixel
/// is empty), occupancy (1 where a point landed).
std::vector<float> geometryChannels(const RangeImage& image);

/// Input and geometry tensors (1 x C x H x W, channels_last) of a range image.
std::pair<torch::Tensor, torch::Tensor> imageTensors(const RangeImage& image);

/// What a model that reads shape alone sees: every occupied pixel's remission channel of
/// `input` (imageTensors' input of `image`) becomes the mean remission of `image`'s occupied
/// pixels, normalised by `normalization`. An image with no point is left as it is.
void flattenRemission(torch::Tensor& input, const RangeImage& image, const ChannelNormalization& normalization);

}  // namespace pcl_smac::net
