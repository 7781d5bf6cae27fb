#pragma once
/// \file data_paths.h
/// Finds the project's data directory (class YAML, sensor presets, shipped models) from
/// the build tree and from an installed copy alike.

#include <string>

namespace pcl_smac {

/// The data directory: $PCL_SMAC_DATA_DIR when set, else the source tree's data/ when it
/// still exists (build-tree use), else the installed <prefix>/share/pcl_smac.
/// Throws pcl_smac::Error listing the places tried when none exists.
std::string dataDirectory();

/// `dataDirectory() + "/" + relative`, checked to exist (throws otherwise).
std::string dataFile(const std::string& relative);

}  // namespace pcl_smac
