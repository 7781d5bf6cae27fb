#include "pcl_smac/core/laser_runs.h"

#include <algorithm>
#include <cmath>

namespace pcl_smac {

namespace {

double wrapToPi(double a) { return std::remainder(a, 2.0 * M_PI); }

}  // namespace

std::vector<LaserRun> splitLaserRuns(const Cloud& cloud, std::size_t min_points) {
  std::vector<LaserRun> runs;
  if (cloud.empty()) return runs;
  std::vector<double> yaw(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) yaw[i] = std::atan2(cloud[i].y, cloud[i].x);
  // The sense of rotation is that of most steps between consecutive points (KITTI files
  // turn counter-clockwise from the front, the simulator clockwise from the back); the cut
  // where every sweep starts is the first point's azimuth, set back by half a median step.
  std::vector<double> steps;
  steps.reserve(cloud.size());
  long long balance = 0;
  for (std::size_t i = 1; i < cloud.size(); ++i) {
    const double d = wrapToPi(yaw[i] - yaw[i - 1]);
    if (!std::isfinite(d)) continue;
    balance += d > 0 ? 1 : d < 0 ? -1 : 0;
    steps.push_back(std::abs(d));
  }
  const double sense = balance < 0 ? -1.0 : 1.0;
  double half_step = 0.0;
  if (!steps.empty()) {
    const auto mid = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
    std::nth_element(steps.begin(), mid, steps.end());
    half_step = 0.5 * *mid;
  }
  const double cut = yaw[0] - sense * half_step;
  // Position along the sweep, in [0, 2 pi): it falls back by more than pi where a sweep ends.
  const auto along = [&](std::size_t i) {
    const double u = wrapToPi(sense * (yaw[i] - cut));
    return u < 0 ? u + 2.0 * M_PI : u;
  };
  std::size_t start = 0;
  double previous = along(0);
  const auto close = [&](std::size_t end) {
    if (!runs.empty() && end - start < min_points)
      runs.back().end = end;  // a sliver at the seam belongs to the laser before it
    else
      runs.push_back({start, end});
    start = end;
  };
  for (std::size_t i = 1; i < cloud.size(); ++i) {
    const double u = along(i);
    if (u - previous < -M_PI) close(i);
    previous = u;
  }
  close(cloud.size());
  // A sliver at the very start has no run before it: give it to the next one.
  if (runs.size() > 1 && runs.front().size() < min_points) {
    runs[1].begin = runs.front().begin;
    runs.erase(runs.begin());
  }
  return runs;
}

}  // namespace pcl_smac
