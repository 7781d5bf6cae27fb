#pragma once
/// \file scan_limit_options.h
/// The --max-points option every tool that reads scans offers (see limits.h).

#include <boost/program_options/options_description.hpp>

#include "pcl_smac/core/io/limits.h"

namespace pcl_smac::tools {

/// Adds `--max-points N` to `opts`, bound to `limits.max_points` and defaulting to
/// ScanLimits::defaults() (5 million, or $PCL_SMAC_MAX_POINTS).
void addScanLimitOptions(boost::program_options::options_description& opts, ScanLimits& limits);

}  // namespace pcl_smac::tools
