#pragma once
/// \file laser_runs.h
/// The lasers of a scan stored in laser order (KITTI `.bin`, the simulator's output): each
/// laser's points come in one run that sweeps the azimuth once, all runs in the same sense
/// and from the same start (KITTI: counter-clockwise from the front; the simulator:
/// clockwise from the back), and a new run starts where the sweep wraps back to its start.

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

/// Splits `cloud` where the position along the sweep falls back by more than pi between
/// consecutive points. The sense of the sweep is that of most steps of the azimuth
/// atan2(y, x) between consecutive points; its start is the first point's azimuth, set back
/// by half the median step. Deskewed scans jitter across the seam, which would leave a few
/// points alone: a run shorter than `min_points` is merged into the run before it.
std::vector<LaserRun> splitLaserRuns(const Cloud& cloud, std::size_t min_points = 64);

}  // namespace pcl_smac
