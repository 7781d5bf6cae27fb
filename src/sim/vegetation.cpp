#include "vegetation.h"

namespace pcl_smac::sim::detail {

void Vegetation::addTree(const V2& c, bool on_sidewalk) {
  const float trunk_r = u(0.08, 0.25);
  const Footprint f{c, V2(trunk_r + 0.2f, trunk_r + 0.2f), 0.0f};
  if (!free(f) || (!on_sidewalk && inCorridor(c, -1, 0.2f))) return;
  occupy(f);
  const float z = on_sidewalk ? scene_.roads[0].curb_height : groundZ(c);
  const float crown_base = rng_.chance(0.5) ? u(0.6, 1.8) : u(1.8, 3.5), crown_h = u(3.0, 8.0), crown_r = u(1.8, 4.5);
  const Eigen::Affine3f pose = poseXYZYaw(c.x(), c.y(), z, u(0, 6.28));
  m_.addBar(pose, V3(0, 0, -0.2f), V3(0, 0, crown_base + crown_h * 0.4f), trunk_r, 7, stuff(kTrunk, u(0.3, 0.42)));
  const auto leaves = foliage(u(0.33, 0.48), 0.03f, 0.15f);
  m_.addBlob(pose, V3(0, 0, crown_base + crown_h / 2), V3(crown_r, crown_r * u(0.8, 1.2), crown_h / 2), 5, 9, 0.45f,
             rng_, leaves);
  if (rng_.chance(0.4)) {  // a second lobe makes crowns irregular
    const float dy = u(-1, 1) * crown_r * 0.5f, dx = u(-1, 1) * crown_r * 0.5f;
    m_.addBlob(pose, V3(dx, dy, crown_base + crown_h * 0.7f), V3(crown_r * 0.6f, crown_r * 0.6f, crown_h * 0.35f), 5, 8, 0.4f,
               rng_, leaves);
  }
}

void Vegetation::addTreeBehindSidewalk(const Road& road, int side, float s, float depth) {
  const float sg = side == 0 ? -1.0f : 1.0f;
  const V2 c = road.point(s, sg * (road.corridorOffset(side) + depth));
  addTree(c, false);
}

void Vegetation::addBush(const V2& c, float size) {
  const Footprint f{c, V2(size, size), 0.0f};
  if (!free(f) || inCorridor(c, -1, 0.2f + size)) return;
  occupy(f);
  const Eigen::Affine3f pose = poseXYZYaw(c.x(), c.y(), groundZ(c), u(0, 6.28));
  const auto leaves = foliage(u(0.33, 0.48));
  const float half_height = size * u(0.5, 0.9), half_width = size * u(0.6, 1.0);
  m_.addBlob(pose, V3(0, 0, size * 0.5f), V3(size, half_width, half_height), 4, 7, 0.4f, rng_, leaves);
}

void Vegetation::addShrubBand(const Road& road, int side, float s0, float s1, float d0, float d1) {
  const float sg = side == 0 ? -1.0f : 1.0f;
  const auto leaves = foliage(u(0.33, 0.48), 0.03f, 0.1f);
  const float h = u(0.5, 1.5);
  for (float s = s0 + u(0, 1); s < s1 - 1.0f;) {
    const float len = u(2.5, 5.0);
    if (rng_.chance(0.15)) {  // a gap
      s += len;
      continue;
    }
    const float sm = s + len / 2, dm = (d0 + d1) / 2;
    const V2 c = road.point(sm, sg * (road.corridorOffset(side) + dm));
    const Footprint f{c, V2(len / 2, (d1 - d0) / 2), road.headingAt(sm)};
    if (footprintClear(f, -0.02f) && free(f)) {
      const Eigen::Affine3f pose = poseXYZYaw(c.x(), c.y(), groundZ(c), road.headingAt(sm));
      const float hk = h * u(0.7, 1.3);
      m_.addBlob(pose, V3(0, 0, hk / 2 - 0.1f), V3(len / 2 + 0.3f, (d1 - d0) / 2 + 0.2f, hk / 2 + 0.1f), 4, 7, 0.3f, rng_,
                 leaves);
    }
    s += len;
  }
}

}  // namespace pcl_smac::sim::detail
