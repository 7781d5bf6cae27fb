#pragma once
/// \file occupancy_map.h
/// The ground footprints that the parts of a scene have claimed, so that buildings, trees,
/// furniture and things do not stand in one another (private to the scene generator).

#include <vector>

#include <Eigen/Core>

namespace pcl_smac::sim::detail {

/// An oriented rectangle on the ground plane.
struct Footprint {
  Eigen::Vector2f centre;
  Eigen::Vector2f half;  ///< Half extents along the local axes.
  float yaw;
};

/// Whether two footprints intersect (separating axis test).
bool overlaps(const Footprint& a, const Footprint& b);

/// Every footprint claimed so far in a scene.
class OccupancyMap {
 public:
  /// Whether `f` overlaps none of the claimed footprints.
  bool isFree(const Footprint& f) const;
  /// Claims `f` without a check (for callers that have checked it, and more, themselves).
  void claim(const Footprint& f) { claimed_.push_back(f); }
  /// Claims `f` when it is free; returns whether it did.
  bool tryClaim(const Footprint& f);

 private:
  std::vector<Footprint> claimed_;
};

}  // namespace pcl_smac::sim::detail
