#pragma once
/// \file project_scans.h
/// The range images of every scan under a list of roots, with a progress bar per root: what the
/// tools that adapt a model to a target sensor (smac_adapt_bn, smac_adapt_prior) feed the network.

#include <functional>
#include <string>
#include <vector>

#include "pcl_smac/core/cloud.h"
#include "pcl_smac/core/io/dataset.h"
#include "pcl_smac/core/range/range_projection.h"

namespace pcl_smac::tools {

/// The projected scans and the roots they came from.
struct ProjectedScans {
  std::vector<RangeImage> images;
  std::string names;  ///< "ROOT (N), ROOT (N)": each root with its scan count.
};

/// What projectScans calls for each scan: its file, its cloud and its image.
using ProjectedScansCallback = std::function<void(const ScanFile&, const Cloud&, const RangeImage&)>;

/// Reads and projects every scan of `roots` (listScanFiles' layouts), refusing any that is
/// `out` (refuseOverwrite). `each`, when given, sees every scan file, its cloud and its image
/// after it is projected (to read its labels, for example).
ProjectedScans projectScans(const std::vector<std::string>& roots, const RangeProjection& projection,
                            const std::string& out,
                            const ProjectedScansCallback& each = {});

}  // namespace pcl_smac::tools
