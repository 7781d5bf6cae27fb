#include "pcl_smac/sim/road.h"

#include <algorithm>
#include <cmath>

namespace pcl_smac::sim {

float Road::surfaceZ(float lateral) const {
  const float half = lanesHalfWidth();
  if (crown <= 0.0f || half <= 0.0f) return 0.0f;
  return crown * std::max(0.0f, 1.0f - std::abs(lateral) / half);
}

Eigen::Vector2f Road::point(float s, float lateral) const {
  const float h = headingAt(s);
  const Eigen::Vector2f left(-std::sin(h), std::cos(h));
  Eigen::Vector2f centre;
  if (std::abs(curvature) < 1e-6f) {
    centre = origin + s * Eigen::Vector2f(std::cos(heading), std::sin(heading));
  } else {
    const float r = 1.0f / curvature;  // signed
    const Eigen::Vector2f c = origin + r * Eigen::Vector2f(-std::sin(heading), std::cos(heading));
    centre = c + r * Eigen::Vector2f(std::sin(h), -std::cos(h));
  }
  return centre + lateral * left;
}

Eigen::Vector2f Road::project(const Eigen::Vector2f& p) const {
  if (std::abs(curvature) < 1e-6f) {
    const Eigen::Vector2f t(std::cos(heading), std::sin(heading)), n(-std::sin(heading), std::cos(heading));
    return {(p - origin).dot(t), (p - origin).dot(n)};
  }
  const float r = 1.0f / curvature;
  const Eigen::Vector2f c = origin + r * Eigen::Vector2f(-std::sin(heading), std::cos(heading));
  const Eigen::Vector2f v0 = origin - c, v = p - c;
  float a = std::atan2(v.y(), v.x()) - std::atan2(v0.y(), v0.x());
  while (a > static_cast<float>(M_PI)) a -= 2.0f * static_cast<float>(M_PI);
  while (a < -static_cast<float>(M_PI)) a += 2.0f * static_cast<float>(M_PI);
  const float radius = std::abs(r);
  const float s = curvature > 0 ? a * radius : -a * radius;
  const float lateral = (curvature > 0 ? 1.0f : -1.0f) * (radius - v.norm());
  return {s, lateral};
}

bool Road::covers(const Eigen::Vector2f& p, float right_offset, float left_offset, float margin) const {
  const Eigen::Vector2f sl = project(p);
  if (sl.x() < s_begin - margin || sl.x() > s_end + margin) return false;
  return sl.y() >= 0 ? sl.y() < left_offset + margin : -sl.y() < right_offset + margin;
}

}  // namespace pcl_smac::sim
