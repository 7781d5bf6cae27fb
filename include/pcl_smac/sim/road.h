#pragma once
/// \file road.h
/// A street of the simulated town: a straight line or a circular arc with lanes, optional
/// parallel-parking strips, curbs and sidewalks on each side. Every placement in the scene
/// is made in a road's frame (arc length s along the centreline, lateral offset to the left).

#include <Eigen/Core>

namespace pcl_smac::sim {

struct Road {
  Eigen::Vector2f origin{0.0f, 0.0f};  ///< Centreline point at s = 0.
  float heading = 0.0f;                ///< Direction of travel at s = 0 (radians).
  float curvature = 0.0f;              ///< 1 / radius, positive turning left; 0 for straight.
  float s_begin = -100.0f, s_end = 100.0f;
  float lane_width = 3.2f;
  int lanes_per_direction = 1;
  /// Per side (0 right, 1 left): parallel-parking strip width (0 = none), sidewalk width.
  float parking_width[2] = {0.0f, 0.0f};
  float sidewalk_width[2] = {2.5f, 2.5f};
  /// Per side: grass verge between the curb and the sidewalk (0 = none).
  float verge_width[2] = {0.0f, 0.0f};
  float curb_height = 0.13f;
  /// Camber: height of the carriageway at the centreline above the outer edges of its
  /// driving lanes, which it falls to linearly; parking strips and gutters are at 0.
  float crown = 0.0f;

  /// Half width of the driving lanes.
  float lanesHalfWidth() const { return lane_width * static_cast<float>(lanes_per_direction); }
  /// Lateral distance from the centreline to the curb on a side.
  float curbOffset(int side) const { return lanesHalfWidth() + parking_width[side]; }
  /// Lateral distance to the inner edge of the sidewalk (after the verge).
  float walkOffset(int side) const { return curbOffset(side) + verge_width[side]; }
  /// Lateral distance to the outer edge of the sidewalk.
  float corridorOffset(int side) const { return walkOffset(side) + sidewalk_width[side]; }

  /// Height of the road surface at `lateral` (the camber; 0 beyond the driving lanes).
  float surfaceZ(float lateral) const;
  /// World point at arc length s and lateral offset (left positive).
  Eigen::Vector2f point(float s, float lateral) const;
  /// Direction of travel at s.
  float headingAt(float s) const { return heading + curvature * s; }
  /// Arc length and lateral offset of a world point (valid near the road).
  Eigen::Vector2f project(const Eigen::Vector2f& p) const;
  /// Whether p lies within [s_begin, s_end] and within `lateral_limit(side)` of the
  /// centreline, where the limit is the given offset on p's side plus `margin`.
  bool covers(const Eigen::Vector2f& p, float right_offset, float left_offset, float margin) const;
};

}  // namespace pcl_smac::sim
