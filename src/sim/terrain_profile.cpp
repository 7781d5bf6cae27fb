#include "terrain_profile.h"

#include <algorithm>
#include <cmath>

namespace pcl_smac::sim::detail {

float TerrainProfile::height(const std::vector<Road>& roads, float x, float y) const {
  const Eigen::Vector2f q(x, y);
  float clearance = 1e9f;
  for (const Road& road : roads) {
    const Eigen::Vector2f sl = road.project(q);
    const float ds = std::max({road.s_begin - sl.x(), sl.x() - road.s_end, 0.0f});
    const float dl = std::max(std::abs(sl.y()) - road.corridorOffset(sl.y() >= 0 ? 1 : 0), 0.0f);
    const float inside = (ds == 0.0f && dl == 0.0f) ? -1.0f : std::sqrt(ds * ds + dl * dl);
    clearance = std::min(clearance, inside);
  }
  const float curb = roads[0].curb_height;
  if (clearance < 0.0f) return -0.25f;
  float h = curb - 0.03f;
  if (clearance > rise_start) h += std::clamp(rise_grade * (clearance - rise_start), -rise_max, rise_max);
  float hills = 0.0f;
  for (int k = 0; k < 3; ++k) hills += hill_amp[k] * std::sin(hill_fx[k] * x + hill_ph[k]) * std::sin(hill_fy[k] * y);
  return h + std::min(1.0f, clearance / 6.0f) * hills;
}

}  // namespace pcl_smac::sim::detail
