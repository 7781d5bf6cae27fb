#pragma once
/// \file laser_runs.h
/// The lasers of a scan stored in laser order (KITTI `.bin`, the simulator's output): each
/// laser's points come in one run of increasing azimuth, and a new run starts where the
/// azimuth wraps from +pi back to -pi.

#include <cstddef>
#include <vector>

#include "pcl_smac/core/io.h"

namespace pcl_smac {

/// Points [begin, end) of a cloud, one laser's sweep.
struct LaserRun {
  std::size_t begin = 0;
  std::size_t end = 0;
  std::size_t size() const { return end - begin; }
};

/// Splits `cloud` where the azimuth atan2(y, x) drops by more than pi between consecutive
/// points. Deskewed scans jitter across the seam at +-pi, which would leave a few points
/// alone: a run shorter than `min_points` is merged into the run before it.
std::vector<LaserRun> splitLaserRuns(const Cloud& cloud, std::size_t min_points = 64);

}  // namespace pcl_smac
