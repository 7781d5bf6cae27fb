#pragma once
/// \file facade_support.h
/// The non-template part of pcl::SMACPanopticSegmentation, compiled into the facade
/// library (pcl_smac::pcl_smac), which links the network privately: finding and loading
/// the shipped model without LibTorch in any header.

#include <memory>
#include <string>

#include "pcl_smac/core/pipeline/semantic_backend.h"

namespace pcl_smac {

/// The shipped default model: `<data>/models/default.smac` when present, else the first
/// `*.smac` file in `<data>/models` (sorted by name), where <data> is dataDirectory()
/// (the source tree's data/ from a build tree, <prefix>/share/pcl_smac when installed,
/// or $PCL_SMAC_DATA_DIR). Returns "" when there is none.
std::string defaultModelPath();

/// Loads a model file through the network library (registering its loader first).
/// Throws pcl_smac::Error naming the file and the problem, or saying that this build has
/// no network library.
std::shared_ptr<SemanticBackend> loadModelBackend(const std::string& path);

/// Whether this build of the facade can load model files (the network library is linked).
bool facadeHasNetwork();

}  // namespace pcl_smac
