#include "pedestrians.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "pcl_smac/sim/thing_models.h"

namespace pcl_smac::sim::detail {

void Pedestrians::addSidewalkGroups(int r, int side) {
  const Road& road = scene_.roads[r];
  const float sg = side == 0 ? -1.0f : 1.0f;
  const float length = road.s_end - road.s_begin;
  const int groups = static_cast<int>(std::round(length / 200.0 * rng_.uniform(0.5, 3) * p_.thing_density));
  for (int g = 0; g < groups; ++g) {
    const float s = u(road.s_begin, road.s_end);
    const float lat = sg * (road.walkOffset(side) + road.sidewalk_width[side] * u(0.3, 0.7));
    if (inCarriage(road.point(s, lat), r, 0.5f)) continue;
    const int size = rng_.chance(0.4 + 0.4 * p_.crowdedness) ? rng_.uniformInt(2, 2 + static_cast<int>(4 * p_.crowdedness)) : 1;
    const bool walking = rng_.chance(p_.moving_share);
    float speed = 0.0f;
    if (walking) {
      speed = u(0.8, 1.7);
      if (!rng_.chance(0.5)) speed = -speed;
    }
    const float spacing = static_cast<float>(0.45 + 0.5 * (1.0 - p_.crowdedness) * rng_.uniform());
    for (int k = 0; k < size; ++k) {
      const float ds = (k % 2) * spacing * u(0.8, 1.2) + (k / 2) * spacing * 1.2f;
      const float dl = (k % 2 == 0 ? 0.0f : 1.0f) * u(-0.4, 0.4);
      const float latk = std::clamp(lat + dl + (k / 2) * sg * 0.1f, sg > 0 ? road.walkOffset(1) + 0.3f : -road.corridorOffset(0) + 0.3f,
                                    sg > 0 ? road.corridorOffset(1) - 0.3f : -road.walkOffset(0) - 0.3f);
      placePerson(road.point(s + ds, latk), road.headingAt(s) + (speed < 0 ? kPi : 0.0f) + u(-0.3, 0.3), r, walking,
                  s + ds, latk, speed);
    }
  }
}

void Pedestrians::addZebraCrossers(int r) {
  if (p_.thing_density <= 0.0) return;
  const Road& main = scene_.roads[0];
  const Road& cross = scene_.roads[r];
  const float sc = main.project(cross.origin).x();
  // Pedestrians on the zebra crossings of the main street, walking across it.
  for (float side : {-1.0f, 1.0f}) {
    if (!rng_.chance(0.5 * std::min(1.0, p_.thing_density))) continue;
    const float sz = sc + side * (cross.corridorOffset(side > 0 ? 1 : 0) + 2.5f);
    const float lat_cross = cross.project(main.point(sz, 0)).y();
    for (int k = rng_.uniformInt(1, 3); k > 0; --k) {
      const float across = u(-main.lanesHalfWidth(), main.lanesHalfWidth());
      const float s_cross = cross.project(main.point(sz, across)).x();
      const float speed = rng_.chance(0.5) ? u(0.9, 1.6) : -u(0.9, 1.6);
      const float lat = lat_cross + u(-0.8, 0.8);
      placePerson(cross.point(s_cross, lat), cross.headingAt(s_cross), r, true, s_cross, lat, speed);
    }
  }
}

void Pedestrians::placePerson(const V2& c, float yaw, int r, bool walking, float s, float lat, float speed) {
  if (!reserve({c, V2(0.22f, 0.22f), yaw})) return;
  const float height = static_cast<float>(rng_.normalClamped(1.72, 0.1, 1.2, 2.0));
  // On the carriageway: its camber (a walker's own path adds its road's camber when it moves).
  const float z = inCarriage(c, -1, -0.05f) ? (walking ? 0.0f : carriageZ(c)) : scene_.roads[r].curb_height;
  if (walking) {
    MovingThing thing;
    thing.road = r;
    thing.s = s;
    thing.lateral = lat;
    thing.speed = speed;
    const ThingLabel label{kMovingPerson, newInstance(), u(0.15, 0.4)};
    const float stride = u(0.3, 1.0);
    addPerson(thing.mesh, poseXYZYaw(0, 0, z, speed < 0 ? kPi : 0.0f), height, stride, label, rng_);
    scene_.moving.push_back(std::move(thing));
  } else {
    const ThingLabel label{kPerson, newInstance(), u(0.15, 0.4)};
    const float stride = u(0, 0.4);
    addPerson(m_, poseXYZYaw(c.x(), c.y(), z, yaw), height, stride, label, rng_);
  }
}

}  // namespace pcl_smac::sim::detail
