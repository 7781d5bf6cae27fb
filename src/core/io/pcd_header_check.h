#pragma once
// Internal to pcl_smac_core: a pre-check of PCD headers before PCL's reader sees them.
#include <string>

#include "pcl_smac/core/io/limits.h"

namespace pcl_smac::detail {

/// Throws pcl_smac::Error naming `path` when the PCD header is malformed (field sizes
/// other than 1, 2, 4, 8; counts or point counts that do not parse; an entry repeated,
/// out of the format's order or after DATA; a line that is no entry before DATA; SIZE
/// without TYPE), declares more points than `limits.max_points`, or declares more data
/// than the file can hold. PCL's reader applies header entries in file order and keeps
/// reading them after DATA, sizes its buffer when it meets POINTS and allocates
/// width x height x point_step bytes before reading anything, so a 200-byte file could
/// otherwise make it allocate gigabytes or write past its buffer (found by
/// fuzz/fuzz_read_pcd).
void checkPcdHeader(const std::string& path, const ScanLimits& limits);

}  // namespace pcl_smac::detail
