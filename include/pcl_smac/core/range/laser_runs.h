#pragma once
/// \file laser_runs.h
/// The lasers of a scan stored in laser order (KITTI `.bin`, the simulator's output). Each
/// laser's sweep starts and ends facing forward (azimuth 0) and its azimuth rises through
/// +pi, wraps to -pi and rises back to 0: the elevation is continuous across the wrap at
/// +-pi and jumps to the next laser where the azimuth crosses 0 upwards.

#include <cstddef>
#include <vector>

#include "pcl_smac/core/cloud.h"

namespace pcl_smac {

/// Points [begin, end) of a cloud, one laser's sweep.
struct LaserRun {
  std::size_t begin = 0;
  std::size_t end = 0;
  std::size_t size() const { return end - begin; }
};

/// Splits `cloud` where the azimuth atan2(y, x) of consecutive points goes from below 0 to
/// 0 or above (by less than pi, which excludes the wrap at +-pi). Deskewed scans jitter
/// about the forward direction, which would leave a few points alone: a run shorter than
/// `min_points` is merged into the run before it.
std::vector<LaserRun> splitLaserRuns(const Cloud& cloud, std::size_t min_points = 64);

}  // namespace pcl_smac
