#pragma once
/// \file simulated_scan.h
/// One simulated scan: the KITTI-style cloud and its SemanticKITTI labels.

#include <cstdint>
#include <vector>

#include "pcl_smac/core/cloud.h"

namespace pcl_smac::sim {

struct SimulatedScan {
  /// x, y, z in the sensor frame (KITTI), intensity = remission in [0, 1]. Unorganised.
  pcl_smac::Cloud cloud;
  /// One label per point: raw semantic id | instance << 16 (encodePanoptic).
  std::vector<std::uint32_t> labels;
};

}  // namespace pcl_smac::sim
