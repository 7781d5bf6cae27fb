#include "vehicles.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "pcl_smac/sim/thing_models.h"

namespace pcl_smac::sim::detail {
namespace {

TriangleMesh rotated(const TriangleMesh& mesh) {
  TriangleMesh out;
  out.append(mesh, poseXYZYaw(0, 0, 0, kPi));
  return out;
}

}  // namespace

void Vehicles::addParkedRow(int r, int side) {
  const Road& road = scene_.roads[r];
  if (road.parking_width[side] <= 0 || p_.thing_density <= 0.0) return;
  const float sg = side == 0 ? -1.0f : 1.0f;
  const float lat = sg * (road.lanesHalfWidth() + road.parking_width[side] / 2 + 0.1f);
  const double crowd = p_.crowdedness;
  float s = road.s_begin + u(0, 5);
  while (s < road.s_end - 5) {
    if (rng_.chance(std::min(0.95, 0.55 / std::max(0.05, p_.thing_density)))) {  // an empty stretch
      s += u(4, 20);
      continue;
    }
    const double kind = rng_.uniform();
    ThingSize size;
    CarBody body = static_cast<CarBody>(rng_.uniformInt(0, 3));
    std::uint16_t semantic = kCar;
    if (kind < 0.06) {
      size = {u(5.5, 8.0), u(2.1, 2.5), u(2.6, 3.4)};
      semantic = kTruck;
    } else if (kind < 0.1) {
      size = {u(4.5, 7.0), u(2.0, 2.4), u(2.2, 3.0)};
      semantic = kOtherVehicle;
    } else {
      size = sampleCarSize(body, rng_);
    }
    const float gap = static_cast<float>(0.15 + rng_.uniform() * (0.4 + 1.6 * (1.0 - crowd)));
    const float sm = s + size.length / 2;
    const V2 c = road.point(sm, lat);
    const float yaw = road.headingAt(sm) + (side == 1 ? kPi : 0.0f) + u(-0.03, 0.03);
    const Footprint f{c, V2(size.length / 2, size.width / 2), yaw};
    if (!inCarriage(c, r, 6.0f) && reserve(f)) {
      const Eigen::Affine3f pose = poseXYZYaw(c.x(), c.y(), carriageZ(c), yaw);
      const ThingLabel label{semantic, newInstance(), carAlbedo()};
      if (semantic == kTruck)
        addTruck(m_, pose, size, rng_.chance(0.3), label, rng_);
      else if (semantic == kOtherVehicle)
        addBoxVehicle(m_, pose, size, rng_.chance(0.3), label, rng_);
      else
        addCar(m_, pose, size, body, label, rng_);
      // Someone next to the car: on the sidewalk by the door or in the gap to the next car.
      if (rng_.chance(0.15 + 0.3 * crowd)) {
        const float side_off = rng_.chance(0.6) ? sg * (size.width / 2 + u(0.25, 0.6)) : -sg * (size.width / 2 + u(0.3, 0.6));
        const float turn = u(-3, 3), along = u(-1.5, 1.5);
        pedestrians_.placePerson(road.point(sm + along, lat + side_off), road.headingAt(sm) + turn, r, false, 0, 0);
      }
    }
    s += size.length + gap;
  }
}

void Vehicles::addRoadUsers(int r) {
  const Road& road = scene_.roads[r];
  const float length = road.s_end - road.s_begin;
  const int n = static_cast<int>(std::round(length / 200.0 * rng_.uniform(1.5, 5) * p_.thing_density));
  for (int i = 0; i < n; ++i) {
    const int lanes = road.lanes_per_direction;
    const bool forward = rng_.chance(0.5);
    const int lane = rng_.uniformInt(0, lanes - 1);
    const float lat = (forward ? -1.0f : 1.0f) * road.lane_width * (lane + 0.5f) + u(-0.3, 0.3);
    float s = u(road.s_begin + 5, road.s_end - 5);
    const bool ego_lane = r == 0 && std::abs(lat - scene_.ego_lateral) < road.lane_width * 0.7f;
    if (ego_lane && std::abs(s) < 9) s += s < 0 ? -9.0f : 9.0f;
    const bool moving = ego_lane || rng_.chance(p_.moving_share);
    // Riders are rare in real data but the network must learn them: one in four road users.
    const double kind = rng_.chance(0.25) ? 0.85 + 0.15 * rng_.uniform() : 0.85 * rng_.uniform();
    MovingThing thing;
    thing.road = r;
    thing.s = s;
    thing.lateral = lat;
    float length_m = 4.5f, width_m = 1.8f;
    const std::uint16_t id = newInstance();
    if (kind < 0.7) {
      const CarBody body = static_cast<CarBody>(rng_.uniformInt(0, 3));
      const ThingSize size = sampleCarSize(body, rng_);
      length_m = size.length;
      width_m = size.width;
      addCar(thing.mesh, Eigen::Affine3f::Identity(), size, body, {moving ? kMovingCar : kCar, id, carAlbedo()}, rng_);
      thing.speed = moving ? u(5, 14) : 0.0f;
    } else if (kind < 0.78) {
      const ThingSize size{u(6, 10), u(2.3, 2.55), u(3.0, 3.8)};
      length_m = size.length;
      width_m = size.width;
      addTruck(thing.mesh, Eigen::Affine3f::Identity(), size, false, {moving ? kMovingTruck : kTruck, id, carAlbedo()}, rng_);
      thing.speed = moving ? u(4, 11) : 0.0f;
    } else if (kind < 0.85) {
      const ThingSize size{u(10, 12.5), 2.55f, u(2.9, 3.3)};
      length_m = size.length;
      width_m = size.width;
      addBoxVehicle(thing.mesh, Eigen::Affine3f::Identity(), size, true,
                    {moving ? kMovingOtherVehicle : kOtherVehicle, id, carAlbedo()}, rng_);
      thing.speed = moving ? u(4, 10) : 0.0f;
    } else if (kind < 0.92) {
      length_m = 1.8f;
      width_m = 0.7f;
      const ThingLabel label{moving ? kMovingMotorcyclist : kMotorcyclist, id, u(0.12, 0.3)};
      addMotorcycle(thing.mesh, Eigen::Affine3f::Identity(), label);
      addRider(thing.mesh, Eigen::Affine3f::Identity(), u(1.65, 1.9), true, label, rng_);
      thing.speed = moving ? u(5, 14) : 0.0f;
    } else {
      length_m = 1.8f;
      width_m = 0.6f;
      thing.lateral = (forward ? -1.0f : 1.0f) * (road.lanesHalfWidth() - 0.7f);
      const ThingLabel label{moving ? kMovingBicyclist : kBicyclist, id, u(0.2, 0.45)};
      addBicycle(thing.mesh, Eigen::Affine3f::Identity(), label);
      addRider(thing.mesh, Eigen::Affine3f::Identity(), u(1.6, 1.9), false, label, rng_);
      thing.speed = moving ? u(3, 7) : 0.0f;
    }
    if (ego_lane) thing.speed = std::max(thing.speed, scene_.ego_speed + u(0, 2)) * (s > 0 ? 1.0f : 0.9f);
    if (!forward) thing.speed = -thing.speed;
    const V2 c = road.point(thing.s, thing.lateral);
    const float yaw = road.headingAt(thing.s) + (forward ? 0.0f : kPi);
    if (inCarriage(c, r, 1.0f) || !reserve({c, V2(length_m / 2 + 0.6f, width_m / 2 + 0.3f), yaw})) continue;
    if (!forward) thing.mesh = rotated(thing.mesh);
    if (thing.speed == 0.0f) {
      m_.append(thing.mesh, thing.poseAt(scene_.roads, 0.0));
    } else {
      scene_.moving.push_back(std::move(thing));
    }
  }
}

void Vehicles::addJunctionQueues(int r) {
  if (p_.thing_density <= 0.0) return;
  const Road& main = scene_.roads[0];
  const Road& cross = scene_.roads[r];
  for (int dir : {-1, 1}) {
    if (dir < 0 && cross.s_begin > -5.0f) continue;  // T junction: no arm on that side
    if (!rng_.chance(0.6 * std::min(1.0, p_.thing_density))) continue;
    // Traffic drives on the right: the queue towards the main street uses the lane on the
    // right of a car heading to the crossing.
    const float lat = static_cast<float>(dir) * cross.lane_width * 0.5f;
    float s = static_cast<float>(-dir) * (std::max(main.corridorOffset(0), main.corridorOffset(1)) + u(1.0, 3.0));
    for (int k = rng_.uniformInt(1, 3); k > 0; --k) {
      const CarBody body = static_cast<CarBody>(rng_.uniformInt(0, 3));
      const ThingSize size = sampleCarSize(body, rng_);
      const float sm = s - static_cast<float>(dir) * size.length / 2;
      const V2 c = cross.point(sm, lat);
      const float yaw = cross.headingAt(sm) + (dir > 0 ? kPi : 0.0f);
      if (!reserve({c, V2(size.length / 2, size.width / 2), yaw})) break;
      addCar(m_, poseXYZYaw(c.x(), c.y(), carriageZ(c), yaw), size, body, {kCar, newInstance(), carAlbedo()}, rng_);
      s -= static_cast<float>(dir) * (size.length + u(0.8, 2.5));
    }
  }
}

}  // namespace pcl_smac::sim::detail
