#include "street_furniture.h"

#include <algorithm>
#include <cmath>

#include "pcl_smac/sim/thing_models.h"

namespace pcl_smac::sim::detail {

void StreetFurniture::addAlongSidewalk(int r, int side) {
  const Road& road = scene_.roads[r];
  const float sg = side == 0 ? -1.0f : 1.0f;
  const float curb = road.curbOffset(side), walk = road.sidewalk_width[side];
  const float z = road.curb_height;
  auto onWalk = [&](float s, float lat) { return !inCarriage(road.point(s, lat), r, 0.8f); };
  // Street lights.
  const float light_step = u(28, 50);
  for (float s = road.s_begin + u(0, light_step); s < road.s_end; s += light_step) {
    const float lat = sg * (curb + 0.5f);
    if (!onWalk(s, lat)) continue;
    const V2 c = road.point(s, lat);
    if (!reserve({c, V2(0.25f, 0.25f), 0})) continue;
    const Eigen::Affine3f pose = roadPose(road, s, lat, z);
    const auto metal = stuff(kPole, u(0.18, 0.3));
    const float h = u(5.5, 9.0);
    m_.addBar(pose, V3(0, 0, 0), V3(0, 0, h), u(0.07, 0.13), 8, metal);
    m_.addBar(pose, V3(0, 0, h - 0.2f), V3(0, -sg * 1.6f, h), 0.05f, 5, metal);
    m_.addBox(pose, V3(-0.25f, -sg * 1.6f - 0.2f, h - 0.2f), V3(0.25f, -sg * 1.6f + 0.2f, h + 0.05f), metal);
  }
  // Traffic signs (the plate is traffic-sign, the post is pole).
  for (float s = road.s_begin + u(0, 40); s < road.s_end; s += u(25, 80)) {
    const float lat = sg * (curb + 0.35f);
    if (!onWalk(s, lat)) continue;
    const V2 c = road.point(s, lat);
    if (!reserve({c, V2(0.2f, 0.2f), 0})) continue;
    const Eigen::Affine3f pose = roadPose(road, s, lat, z, side == 0 ? kPi : 0.0f);
    const float h = u(2.0, 2.8);
    m_.addBar(pose, V3(0, 0, 0), V3(0, 0, h + 0.3f), 0.035f, 6, stuff(kPole, u(0.2, 0.32)));
    const auto plate = stuff(kTrafficSign, rng_.chance(0.2) ? u(0.6, 0.9) : u(0.25, 0.5));
    const double pick = rng_.uniform();
    const int kind = pick < 0.5 ? 0 : (pick < 0.85 ? 1 : 2);
    const float a = u(0.5, 0.8);
    if (kind == 0)
      m_.addBar(pose, V3(-0.06f, 0, h), V3(-0.04f, 0, h), a / 2, 10, plate);
    else if (kind == 1)
      m_.addBox(pose, V3(-0.06f, -a / 2, h - a / 2), V3(-0.04f, a / 2, h + a / 2), plate);
    else
      m_.addBox(pose, V3(-0.06f, -a, h - 0.3f), V3(-0.04f, a, h + 0.3f), plate);
  }
  // Avenue trees on wide sidewalks.
  if (walk > 2.6f && rng_.chance(0.5)) {
    const float step = u(7, 13);
    for (float s = road.s_begin + u(0, step); s < road.s_end; s += step) {
      const float lat = sg * (curb + 1.0f);
      if (onWalk(s, lat)) vegetation_.addTree(road.point(s, lat), true);
    }
  }
  // Bollards, bins, benches, bus shelters, parked bicycles and motorcycles.
  for (float s = road.s_begin + u(0, 20); s < road.s_end; s += u(8, 30)) {
    const float lat = sg * (road.walkOffset(side) + u(0.4, std::max(0.5f, walk - 0.4f)));
    if (!onWalk(s, lat)) continue;
    const double x = rng_.uniform();
    if (x < 0.35) {
      addClutter(road.point(s, lat), road.headingAt(s));
    } else if (x < 0.55) {
      addBicycleRack(road, s, sg * (road.corridorOffset(side) - 0.9f), side);
    } else if (x < 0.62 && walk > 2.5f) {
      addShelter(road, s, side);
    } else if (x < 0.75) {
      for (int k = 0; k < rng_.uniformInt(2, 6); ++k) {
        const V2 c = road.point(s + k * 1.5f, sg * (curb + 0.3f));
        if (!onWalk(s + k * 1.5f, sg * (curb + 0.3f)) || !reserve({c, V2(0.12f, 0.12f), 0})) continue;
        m_.addBar(poseXYZYaw(c.x(), c.y(), z, 0), V3(0, 0, 0), V3(0, 0, 0.9f), 0.08f, 6, stuff(kOtherObject, u(0.3, 0.5)));
      }
    } else if (x < 0.85 && rng_.chance(std::min(1.0, p_.thing_density))) {
      const float lat2 = sg * (curb + 0.6f);
      const V2 c = road.point(s, lat2);
      const float yaw = road.headingAt(s) + kPi / 2;
      if (reserve({c, V2(1.1f, 0.45f), yaw}))
        addMotorcycle(m_, poseXYZYaw(c.x(), c.y(), z, yaw), {kMotorcycle, newInstance(), u(0.15, 0.35)});
    }
  }
}

void StreetFurniture::addJunctionSignals() {
  const Road& main = scene_.roads[0];
  for (std::size_t o = 1; o < scene_.roads.size(); ++o) {
    const Road& cross = scene_.roads[o];
    const float sc = main.project(cross.origin).x();
    for (float ds : {-1.0f, 1.0f})
      for (int side = 0; side < 2; ++side) {
        const float s = sc + ds * (cross.corridorOffset(ds > 0 ? 1 : 0) + 1.0f);
        const float lat = (side == 0 ? -1.0f : 1.0f) * (main.curbOffset(side) + 0.5f);
        const V2 c = main.point(s, lat);
        if (inCarriage(c, 0, 0.3f) || !reserve({c, V2(0.2f, 0.2f), 0})) continue;
        const Eigen::Affine3f pose = roadPose(main, s, lat, main.curb_height, ds > 0 ? kPi : 0.0f);
        m_.addBar(pose, V3(0, 0, 0), V3(0, 0, 3.2f), 0.07f, 6, stuff(kPole, 0.25f));
        m_.addBox(pose, V3(-0.15f, -0.15f, 2.2f), V3(0.15f, 0.15f, 3.1f), stuff(kTrafficSign, u(0.3, 0.5)));
      }
  }
}

void StreetFurniture::addClutter(const V2& c, float yaw) {
  const float w = u(0.4, 1.6), d = u(0.4, 0.9), h = u(0.6, 1.5);
  const Footprint f{c, V2(w / 2, d / 2), yaw};
  if (!free(f) || inCarriage(c, -1, 0.3f)) return;
  occupy(f);
  const float z = inCorridor(c, -1, 0.0f) ? scene_.roads[0].curb_height : groundZ(c);
  // Some clutter is unlabeled in SemanticKITTI too (objects the annotators could not name).
  const float albedo = u(0.25, 0.45);
  const std::uint16_t semantic = rng_.chance(0.35) ? kUnlabeled : kOtherObject;
  m_.addBox(poseXYZYaw(c.x(), c.y(), z, yaw), V3(-w / 2, -d / 2, 0), V3(w / 2, d / 2, h), stuff(semantic, albedo));
}

void StreetFurniture::addBicycleRack(const Road& road, float s, float lat, int side) {
  if (p_.thing_density <= 0.0) return;
  const int n = static_cast<int>(std::round(rng_.uniform(1.0, 2.0 + 6.0 * p_.crowdedness) * std::min(1.0, p_.thing_density)));
  const float spacing = static_cast<float>(0.45 + 0.5 * (1.0 - p_.crowdedness) * rng_.uniform());
  for (int k = 0; k < n; ++k) {
    const float sk = s + k * spacing;
    const V2 c = road.point(sk, lat);
    const float yaw = road.headingAt(sk) + kPi / 2 + u(-0.15, 0.15) + (side == 0 ? kPi : 0.0f);
    if (inCarriage(c, -1, 0.8f) || !reserve({c, V2(0.85f, 0.2f), yaw})) continue;
    addBicycle(m_, poseXYZYaw(c.x(), c.y(), road.curb_height, yaw), {kBicycle, newInstance(), u(0.2, 0.5)});
  }
}

void StreetFurniture::addShelter(const Road& road, float s, int side) {
  const float sg = side == 0 ? -1.0f : 1.0f;
  const float lat = sg * (road.corridorOffset(side) - 1.0f);
  const V2 c = road.point(s, lat);
  const float yaw = road.headingAt(s);
  if (!reserve({c, V2(2.0f, 0.8f), yaw})) return;
  const Eigen::Affine3f pose = poseXYZYaw(c.x(), c.y(), road.curb_height, yaw);
  const auto frame = stuff(kOtherStructure, u(0.3, 0.45));
  const auto glass = stuff(kOtherStructure, 0.2f, 0.1f, 0.7f);
  m_.addBox(pose, V3(-2, -0.8f, 2.3f), V3(2, 0.8f, 2.45f), frame);
  m_.addBox(pose, V3(-2, sg * 0.75f - 0.03f, 0.1f), V3(2, sg * 0.75f + 0.03f, 2.3f), glass);
  for (float x : {-1.95f, 1.95f}) m_.addBar(pose, V3(x, sg * 0.75f, 0), V3(x, sg * 0.75f, 2.3f), 0.05f, 5, frame);
}

}  // namespace pcl_smac::sim::detail
