#include "occupancy_map.h"

#include <cmath>

namespace pcl_smac::sim::detail {

using V2 = Eigen::Vector2f;

bool overlaps(const Footprint& a, const Footprint& b) {
  const V2 d = b.centre - a.centre;
  if (d.norm() > a.half.norm() + b.half.norm()) return false;
  const V2 ax[4] = {{std::cos(a.yaw), std::sin(a.yaw)}, {-std::sin(a.yaw), std::cos(a.yaw)},
                    {std::cos(b.yaw), std::sin(b.yaw)}, {-std::sin(b.yaw), std::cos(b.yaw)}};
  for (const V2& axis : ax) {
    const float ra = a.half.x() * std::abs(ax[0].dot(axis)) + a.half.y() * std::abs(ax[1].dot(axis));
    const float rb = b.half.x() * std::abs(ax[2].dot(axis)) + b.half.y() * std::abs(ax[3].dot(axis));
    if (std::abs(d.dot(axis)) > ra + rb) return false;
  }
  return true;
}

bool OccupancyMap::isFree(const Footprint& f) const {
  for (const auto& o : claimed_)
    if (overlaps(f, o)) return false;
  return true;
}

bool OccupancyMap::tryClaim(const Footprint& f) {
  if (!isFree(f)) return false;
  claimed_.push_back(f);
  return true;
}

}  // namespace pcl_smac::sim::detail
