#include "scene_layout.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "pcl_smac/core/error.h"

namespace pcl_smac::sim::detail {
namespace {

/// Whether q lies within `offset` (a Road member: the curb, the corridor's edge) of the
/// centreline, plus `margin`, of any road other than `except`.
bool onAnyRoad(const std::vector<Road>& roads, const V2& q, int except, float margin, float (Road::*offset)(int) const) {
  for (int r = 0; r < static_cast<int>(roads.size()); ++r) {
    if (r == except) continue;
    const Road& road = roads[r];
    if (road.covers(q, (road.*offset)(0), (road.*offset)(1), margin)) return true;
  }
  return false;
}

/// A stuff surface's tag (albedo clamped to [0.01, 1]).
SurfaceTag stuffTag(std::uint16_t semantic, float albedo, float no_return, float transmission) {
  SurfaceTag t;
  t.semantic = semantic;
  t.albedo = std::clamp(albedo, 0.01f, 1.0f);
  t.no_return = no_return;
  t.transmission = transmission;
  return t;
}

}  // namespace

std::uint32_t ScenePart::stuff(std::uint16_t semantic, float albedo, float no_return, float transmission) {
  SurfaceTag t = stuffTag(semantic, albedo, no_return, transmission);
  t.speckle = static_cast<float>(p_.stuffSpeckle(semantic));
  return m_.addTag(t);
}

std::uint32_t ScenePart::foliage(float albedo, float no_return, float transmission) {
  SurfaceTag t = stuffTag(kVegetation, albedo, no_return, transmission);
  t.depth_scatter = static_cast<float>(p_.foliage_depth_scatter);
  t.speckle = static_cast<float>(p_.foliage_remission_speckle);
  return m_.addTag(t);
}

std::uint32_t ScenePart::grass(float albedo) {
  SurfaceTag t = stuffTag(kTerrain, albedo, 0.0f, 0.0f);
  t.speckle = static_cast<float>(p_.grass_remission_speckle);
  t.height_scatter = static_cast<float>(p_.grass_height_scatter);
  t.bump_height = static_cast<float>(p_.grass_bump_height);
  t.bump_scale = static_cast<float>(p_.grass_bump_scale);
  return m_.addTag(t);
}

std::uint16_t ScenePart::newInstance() {
  if (layout_.next_instance >= 65535) throw Error("scene has more than 65534 things");
  return static_cast<std::uint16_t>(layout_.next_instance++);
}

bool ScenePart::inCarriage(const V2& q, int except, float margin) const {
  return onAnyRoad(scene_.roads, q, except, margin, &Road::curbOffset);
}

float ScenePart::carriageZ(const V2& q) const {
  float z = 0.0f;
  for (const Road& road : scene_.roads) {
    const V2 sl = road.project(q);
    if (sl.x() >= road.s_begin && sl.x() <= road.s_end) z = std::max(z, road.surfaceZ(sl.y()));
  }
  return z;
}

bool ScenePart::inCorridor(const V2& q, int except, float margin) const {
  return onAnyRoad(scene_.roads, q, except, margin, &Road::corridorOffset);
}

bool ScenePart::footprintClear(const Footprint& f, float margin) const {
  const V2 ax(std::cos(f.yaw), std::sin(f.yaw)), ay(-std::sin(f.yaw), std::cos(f.yaw));
  for (int i = 0; i < 5; ++i) {
    const V2 q = i == 4 ? f.centre
                        : f.centre + ((i & 1) ? 1.f : -1.f) * f.half.x() * ax + ((i & 2) ? 1.f : -1.f) * f.half.y() * ay;
    if (inCorridor(q, -1, margin)) return false;
  }
  return true;
}

Eigen::Affine3f ScenePart::roadPose(const Road& road, float s, float lateral, float z, float yaw_offset) const {
  const V2 q = road.point(s, lateral);
  return poseXYZYaw(q.x(), q.y(), z, road.headingAt(s) + yaw_offset);
}

}  // namespace pcl_smac::sim::detail
