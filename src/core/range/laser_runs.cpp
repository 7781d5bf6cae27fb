#include "pcl_smac/core/range/laser_runs.h"

#include <cmath>

namespace pcl_smac {

std::vector<LaserRun> splitLaserRuns(const Cloud& cloud, std::size_t min_points) {
  std::vector<LaserRun> runs;
  if (cloud.empty()) return runs;
  std::size_t start = 0;
  double previous = std::atan2(cloud[0].y, cloud[0].x);
  const auto close = [&](std::size_t end) {
    if (!runs.empty() && end - start < min_points)
      runs.back().end = end;  // a sliver at the seam belongs to the laser before it
    else
      runs.push_back({start, end});
    start = end;
  };
  for (std::size_t i = 1; i < cloud.size(); ++i) {
    const double yaw = std::atan2(cloud[i].y, cloud[i].x);
    if (previous < 0.0 && yaw >= 0.0 && yaw - previous < M_PI) close(i);
    previous = yaw;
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
