#include "pcl_smac/core/range/laser_runs.h"

#include <algorithm>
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

LostReturnRuns& LostReturnRuns::operator+=(const LostReturnRuns& o) {
  runs += o.runs;
  lost += o.lost;
  firings += o.firings;
  return *this;
}

LostReturnRuns lostReturnRuns(const Cloud& cloud, double firings_per_revolution, double range_tolerance,
                              double max_range) {
  LostReturnRuns out;
  if (!(firings_per_revolution > 0.0)) return out;
  const double step = 2.0 * M_PI / firings_per_revolution;
  for (const LaserRun& run : splitLaserRuns(cloud)) {
    for (std::size_t i = run.begin + 1; i < run.end; ++i) {
      const auto& a = cloud[i - 1];
      const auto& b = cloud[i];
      double d = std::atan2(b.y, b.x) - std::atan2(a.y, a.x);
      if (d < -M_PI) d += 2.0 * M_PI;  // across the wrap at +-pi
      if (d < 0.0 || d > M_PI / 4.0) continue;  // out of order (deskewing) or a long blind arc
      const long steps = std::lround(d / step);
      out.firings += static_cast<std::size_t>(std::max(1L, steps));
      if (steps < 2) continue;
      const double ra = std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
      const double rb = std::sqrt(b.x * b.x + b.y * b.y + b.z * b.z);
      if (std::max(ra, rb) >= max_range || std::abs(ra - rb) > range_tolerance * std::min(ra, rb)) continue;
      ++out.runs;
      out.lost += static_cast<std::size_t>(steps - 1);
    }
  }
  return out;
}

std::optional<double> secondDifferenceAlongLaser(const Cloud& cloud, std::size_t i, double max_step,
                                                 double max_range) {
  if (i == 0 || i + 1 >= cloud.size()) return std::nullopt;
  const auto neighbours = [max_step](const pcl::PointXYZI& a, const pcl::PointXYZI& b) {
    double d = std::abs(std::atan2(a.y, a.x) - std::atan2(b.y, b.x));
    d = std::min(d, 2.0 * M_PI - d);
    return d > 1e-7 && d <= max_step;
  };
  const auto& a = cloud[i - 1];
  const auto& b = cloud[i];
  const auto& c = cloud[i + 1];
  const double ra = a.getVector3fMap().cast<double>().norm(), rb = b.getVector3fMap().cast<double>().norm(),
               rc = c.getVector3fMap().cast<double>().norm();
  if (!std::isfinite(ra + rb + rc) || !(rb > 0.0) || rb >= max_range) return std::nullopt;
  if (!neighbours(a, b) || !neighbours(b, c)) return std::nullopt;
  return std::abs(ra - 2.0 * rb + rc);
}

}  // namespace pcl_smac
