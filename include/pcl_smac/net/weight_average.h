#pragma once
/// \file weight_average.h
/// Uniform averages of model weights ("model soups"): several models of one architecture,
/// trained on the same sensor and input from a common start, become one model whose
/// parameters and BatchNorm running statistics are their means.

#include <string>
#include <vector>

#include "pcl_smac/net/model_io.h"

namespace pcl_smac::net {

/// Averages the models in `paths` (at least one; `expected_classes` as in readModel). Every
/// model must have the first one's architecture, class count, sensor, input normalisation
/// and remission input, or a pcl_smac::Error names the file that differs and how. The result
/// keeps the first model's description; its notes list the averaged files
/// (`averaged_from`). Integer buffers (BatchNorm's batch counters) are the first model's.
LoadedModel averageModels(const std::vector<std::string>& paths, int expected_classes = -1);

}  // namespace pcl_smac::net
