#pragma once
/// \file laser_runs.h
/// The lasers of a scan stored in laser order (KITTI `.bin`, the simulator's output). Each
/// laser's sweep starts and ends facing forward (azimuth 0) and its azimuth rises through
/// +pi, wraps to -pi and rises back to 0: the elevation is continuous across the wrap at
/// +-pi and jumps to the next laser where the azimuth crosses 0 upwards.

#include <cstddef>
#include <limits>
#include <optional>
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

/// Runs of lost returns along the lasers of a scan stored in laser order: an azimuth step of
/// k firings between consecutive returns of one laser is a run of k - 1 lost returns. Only
/// runs between two returns of one surface count (ranges within `range_tolerance` of the
/// nearer one, both nearer than `max_range` metres), so that sky and the edges of objects
/// are not taken for lost returns.
struct LostReturnRuns {
  std::size_t runs = 0;      ///< Runs of at least one lost return.
  std::size_t lost = 0;      ///< Lost returns in them.
  std::size_t firings = 0;   ///< Firings the scan's lasers swept (returns and lost ones).
  /// Mean lost returns per run (0 without runs).
  double meanLength() const { return runs ? static_cast<double>(lost) / static_cast<double>(runs) : 0.0; }
  LostReturnRuns& operator+=(const LostReturnRuns& o);
};

/// The runs of `cloud` (lasers from splitLaserRuns) for a sensor firing
/// `firings_per_revolution` times per laser and turn.
LostReturnRuns lostReturnRuns(const Cloud& cloud, double firings_per_revolution, double range_tolerance = 0.05,
                              double max_range = 20.0);

/// |r(i-1) - 2 r(i) + r(i+1)|, the second difference of range at point i of a cloud stored in
/// laser order, when points i-1, i and i+1 are neighbours along one laser (each within
/// `max_step` radians of the next in azimuth, none at the same azimuth), finite, and point i
/// lies at a range in (0, max_range); nothing otherwise (also for the first and last point).
std::optional<double> secondDifferenceAlongLaser(const Cloud& cloud, std::size_t i, double max_step,
                                                 double max_range = std::numeric_limits<double>::infinity());

}  // namespace pcl_smac
