#include <algorithm>
#include <cmath>
#include <string>

#include "pcl_smac/core/error.h"
#include "pcl_smac/sim/random.h"
#include "pcl_smac/sim/scene.h"
#include "pcl_smac/sim/thing_models.h"

#include "backdrop.h"

namespace pcl_smac::sim {
namespace {

using V2 = Eigen::Vector2f;
using V3 = Eigen::Vector3f;
constexpr float kPi = 3.14159265f;

// SemanticKITTI raw ids.
enum Raw : std::uint16_t {
  kUnlabeled = 0, kCar = 10, kBicycle = 11, kMotorcycle = 15, kTruck = 18, kOtherVehicle = 20, kPerson = 30, kBicyclist = 31,
  kMotorcyclist = 32, kRoad = 40, kParking = 44, kSidewalk = 48, kOtherGround = 49, kBuilding = 50, kFence = 51,
  kOtherStructure = 52, kLaneMarking = 60, kVegetation = 70, kTrunk = 71, kTerrain = 72, kPole = 80,
  kTrafficSign = 81, kOtherObject = 99, kMovingCar = 252, kMovingBicyclist = 253, kMovingPerson = 254,
  kMovingMotorcyclist = 255, kMovingBus = 257, kMovingTruck = 258, kMovingOtherVehicle = 259
};

// A footprint on the ground plane, for keeping things and furniture apart.
struct Footprint {
  V2 centre;
  V2 half;  // half extents along the local axes
  float yaw;
};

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

class SceneBuilder {
 public:
  SceneBuilder(const SceneParams& params, std::uint64_t seed, double ego_speed, double ego_travel, Scene& scene)
      : p_(params), seed_(seed), rng_(seed), scene_(scene), m_(scene.static_mesh), ego_travel_(static_cast<float>(ego_travel)) {
    scene_.ego_speed = static_cast<float>(ego_speed);
  }

  void build() {
    m_.reserve(120000, 60000);
    layoutRoads();
    terrainProfile();
    for (int r = 0; r < static_cast<int>(scene_.roads.size()); ++r) roadSurface(r);
    terrain();
    for (int r = 0; r < static_cast<int>(scene_.roads.size()); ++r) {
      for (int side = 0; side < 2; ++side) {
        frontage(r, side);
        furniture(r, side);
      }
      for (bool at_end : {false, true}) endCap(r, at_end);
    }
    intersectionFurniture();
    for (int r = 0; r < static_cast<int>(scene_.roads.size()); ++r) {
      for (int side = 0; side < 2; ++side) parkedRow(r, side);
      roadUsers(r);
      for (int side = 0; side < 2; ++side) pedestrians(r, side);
    }
    for (int r = 1; r < static_cast<int>(scene_.roads.size()); ++r) intersectionTraffic(r);
    if (p_.backdrop) backdrop();
    scene_.thing_count = next_instance_ - 1;
  }

 private:
  // ---- helpers --------------------------------------------------------------------------
  float u(double a, double b) { return static_cast<float>(rng_.uniform(a, b)); }
  std::uint32_t stuff(std::uint16_t semantic, float albedo, float no_return = 0.0f, float transmission = 0.0f) {
    SurfaceTag t;
    t.semantic = semantic;
    t.albedo = std::clamp(albedo, 0.01f, 1.0f);
    t.no_return = no_return;
    t.transmission = transmission;
    return m_.addTag(t);
  }
  std::uint16_t newInstance() {
    if (next_instance_ >= 65535) throw Error("scene has more than 65534 things");
    return static_cast<std::uint16_t>(next_instance_++);
  }
  bool reserve(const Footprint& f) {
    for (const auto& o : occupied_)
      if (overlaps(f, o)) return false;
    occupied_.push_back(f);
    return true;
  }
  bool free(const Footprint& f) const {
    for (const auto& o : occupied_)
      if (overlaps(f, o)) return false;
    return true;
  }
  // Inside the lanes or parking strips of any road other than `except`.
  bool inCarriage(const V2& q, int except, float margin) const {
    for (int r = 0; r < static_cast<int>(scene_.roads.size()); ++r) {
      if (r == except) continue;
      const Road& road = scene_.roads[r];
      if (road.covers(q, road.curbOffset(0), road.curbOffset(1), margin)) return true;
    }
    return false;
  }
  // Inside the corridor (lanes, parking, sidewalks) of any road other than `except` (-1: all).
  bool inCorridor(const V2& q, int except, float margin) const {
    for (int r = 0; r < static_cast<int>(scene_.roads.size()); ++r) {
      if (r == except) continue;
      const Road& road = scene_.roads[r];
      if (road.covers(q, road.corridorOffset(0), road.corridorOffset(1), margin)) return true;
    }
    return false;
  }
  bool footprintClear(const Footprint& f, float margin) const {
    const V2 ax(std::cos(f.yaw), std::sin(f.yaw)), ay(-std::sin(f.yaw), std::cos(f.yaw));
    for (int i = 0; i < 5; ++i) {
      const V2 q = i == 4 ? f.centre
                          : f.centre + ((i & 1) ? 1.f : -1.f) * f.half.x() * ax + ((i & 2) ? 1.f : -1.f) * f.half.y() * ay;
      if (inCorridor(q, -1, margin)) return false;
    }
    return true;
  }
  Eigen::Affine3f roadPose(const Road& road, float s, float lateral, float z, float yaw_offset = 0.0f) const {
    const V2 q = road.point(s, lateral);
    return poseXYZYaw(q.x(), q.y(), z, road.headingAt(s) + yaw_offset);
  }
  float groundZ(const V2& q) const { return terrainHeight(q.x(), q.y()); }

  // ---- layout ---------------------------------------------------------------------------
  void layoutRoads() {
    const float extent = static_cast<float>(p_.extent);
    Road main;
    main.lanes_per_direction = rng_.chance(0.15) ? 2 : 1;
    main.lane_width = u(2.8, 3.5);
    for (int side = 0; side < 2; ++side) {
      main.parking_width[side] = rng_.chance(0.45) ? u(2.0, 2.5) : 0.0f;
      main.sidewalk_width[side] = u(1.6, 4.0);
      main.verge_width[side] = rng_.chance(0.25) ? u(0.6, 2.2) : 0.0f;
    }
    main.curb_height = u(0.1, 0.16);
    if (rng_.chance(p_.curve_probability)) main.curvature = (rng_.chance(0.5) ? 1.f : -1.f) / u(60, 250);
    main.heading = 0.0f;
    main.s_begin = -extent;
    main.s_end = extent + ego_travel_;
    scene_.ego_lateral = -main.lane_width * (main.lanes_per_direction - 0.5f);
    if (main.lanes_per_direction == 2 && rng_.chance(0.5)) scene_.ego_lateral = -main.lane_width * 0.5f;
    scene_.ego_lateral += u(-0.3, 0.3);
    scene_.roads.push_back(main);
    // Crossing streets.
    std::vector<float> crossings;
    if (rng_.chance(p_.intersection_probability)) crossings.push_back(u(-35, 45));
    if (rng_.chance(p_.intersection_probability * 0.5)) crossings.push_back(rng_.chance(0.5) ? u(-95, -60) : u(60, 100));
    if (ego_travel_ > 40.0f && rng_.chance(p_.intersection_probability)) crossings.push_back(u(40, ego_travel_));
    for (float sc : crossings) {
      Road cross;
      cross.lanes_per_direction = rng_.chance(0.2) ? 2 : 1;
      cross.lane_width = u(2.8, 3.5);
      for (int side = 0; side < 2; ++side) {
        cross.parking_width[side] = rng_.chance(0.5) ? u(2.0, 2.4) : 0.0f;
        cross.sidewalk_width[side] = u(1.8, 4.0);
        cross.verge_width[side] = rng_.chance(0.3) ? u(0.8, 2.5) : 0.0f;
      }
      cross.curb_height = main.curb_height;
      cross.origin = main.point(sc, 0.0f);
      cross.heading = main.headingAt(sc) + kPi / 2 + u(-0.25, 0.25);
      cross.s_begin = rng_.chance(0.3) ? -1.0f : -extent * 0.8f;  // sometimes a T junction
      cross.s_end = extent * 0.8f;
      scene_.roads.push_back(cross);
    }
  }

  // ---- terrain --------------------------------------------------------------------------
  void terrainProfile() {
    const int kind = rng_.uniformInt(0, 3);
    rise_start_ = u(2, 10);
    rise_grade_ = kind == 1 ? u(0.1, 0.45) : (kind == 2 ? -u(0.05, 0.15) : 0.0f);
    rise_max_ = kind == 1 ? u(1, 4) : 0.6f;
    for (int k = 0; k < 3; ++k) {
      hill_amp_[k] = u(0.05, 0.35);
      hill_fx_[k] = u(0.01, 0.08);
      hill_fy_[k] = u(0.01, 0.08);
      hill_ph_[k] = u(0, 6.28);
    }
  }
  float terrainHeight(float x, float y) const {
    const V2 q(x, y);
    float clearance = 1e9f;
    for (const Road& road : scene_.roads) {
      const V2 sl = road.project(q);
      const float ds = std::max({road.s_begin - sl.x(), sl.x() - road.s_end, 0.0f});
      const float dl = std::max(std::abs(sl.y()) - road.corridorOffset(sl.y() >= 0 ? 1 : 0), 0.0f);
      const float inside = (ds == 0.0f && dl == 0.0f) ? -1.0f : std::sqrt(ds * ds + dl * dl);
      clearance = std::min(clearance, inside);
    }
    const float curb = scene_.roads[0].curb_height;
    if (clearance < 0.0f) return -0.25f;
    float h = curb - 0.03f;
    if (clearance > rise_start_)
      h += std::clamp(rise_grade_ * (clearance - rise_start_), -rise_max_, rise_max_);
    float hills = 0.0f;
    for (int k = 0; k < 3; ++k) hills += hill_amp_[k] * std::sin(hill_fx_[k] * x + hill_ph_[k]) * std::sin(hill_fy_[k] * y);
    return h + std::min(1.0f, clearance / 6.0f) * hills;
  }
  void terrain() {
    const float e = static_cast<float>(p_.extent) + 10.0f;
    const V2 a = scene_.roads[0].point(scene_.roads[0].s_end, 0);
    const float x0 = std::min(-e, a.x() - e * 0.5f), x1 = std::max(e, a.x() + e * 0.5f);
    const float y0 = std::min(-e, a.y() - e * 0.5f), y1 = std::max(e, a.y() + e * 0.5f);
    const int nx = std::max(8, static_cast<int>((x1 - x0) / 3.5f)), ny = std::max(8, static_cast<int>((y1 - y0) / 3.5f));
    const auto grass = stuff(kTerrain, u(0.36, 0.46));
    m_.addHeightField(x0, y0, x1, y1, nx, ny, [this](float x, float y) { return terrainHeight(x, y); }, grass);
  }

  // ---- road surface, markings, sidewalks -------------------------------------------------
  void roadSurface(int r) {
    const Road& road = scene_.roads[r];
    const auto asphalt = stuff(kRoad, u(0.27, 0.34));
    const auto parking = stuff(kParking, u(0.36, 0.46));
    const auto walk = stuff(kSidewalk, u(0.38, 0.48));
    const auto paint = stuff(kLaneMarking, u(0.55, 0.7));
    const auto verge = stuff(kTerrain, u(0.36, 0.46));
    const float ds = std::abs(road.curvature) > 0 ? 2.0f : 4.0f;
    const float curb = road.curb_height;
    const float lanes = road.lanesHalfWidth();
    const bool dashed_centre = rng_.chance(0.6);
    const bool centre_line = rng_.chance(0.75), edge_lines = rng_.chance(0.4);
    for (float s = road.s_begin; s < road.s_end - 1e-3f; s += ds) {
      const float s1 = std::min(s + ds, road.s_end);
      const float sm = (s + s1) / 2;
      // Each street's surfaces sit a millimetre above the previous street's, so that where
      // two overlap (crossings, corners) the nearer one wins whatever the BVH's order.
      auto quad = [&](float l0, float l1, float z_surface, std::uint32_t t) {
        const float z = z_surface + 0.001f * static_cast<float>(r);
        const V2 a = road.point(s, l0), b = road.point(s1, l0), c = road.point(s1, l1), d = road.point(s, l1);
        m_.addQuad(V3(a.x(), a.y(), z), V3(b.x(), b.y(), z), V3(c.x(), c.y(), z), V3(d.x(), d.y(), z), t);
      };
      auto vertical = [&](float l, float z0, float z1, std::uint32_t t) {
        const V2 a = road.point(s, l), b = road.point(s1, l);
        m_.addQuad(V3(a.x(), a.y(), z0), V3(b.x(), b.y(), z0), V3(b.x(), b.y(), z1), V3(a.x(), a.y(), z1), t);
      };
      quad(-lanes, lanes, 0.0f, asphalt);
      for (int side = 0; side < 2; ++side) {
        const float sg = side == 0 ? -1.0f : 1.0f;
        const V2 mid_parking = road.point(sm, sg * (lanes + road.parking_width[side] / 2));
        if (road.parking_width[side] > 0)
          quad(sg * lanes, sg * road.curbOffset(side), 0.0f, inCarriage(mid_parking, r, 0.0f) ? asphalt : parking);
        const V2 mid_walk = road.point(sm, sg * (road.curbOffset(side) + road.sidewalk_width[side] / 2));
        if (inCarriage(mid_walk, r, 0.8f) || inCarriage(road.point(sm, sg * road.curbOffset(side)), r, 0.5f)) continue;
        if (road.verge_width[side] > 0) quad(sg * road.curbOffset(side), sg * road.walkOffset(side), curb + 0.01f, verge);
        quad(sg * road.walkOffset(side), sg * road.corridorOffset(side), curb, walk);
        vertical(sg * road.curbOffset(side), 0.0f, curb, walk);
      }
      // Markings stop inside crossings.
      if (inCarriage(road.point(sm, 0), r, 1.5f)) continue;
      const float z = 0.006f;
      const bool dash_on = std::fmod(s - road.s_begin, 8.0f) < 4.0f;
      if (centre_line && (!dashed_centre || dash_on)) quad(-0.06f, 0.06f, z, paint);
      if (road.lanes_per_direction == 2 && dash_on) {
        quad(road.lane_width - 0.06f, road.lane_width + 0.06f, z, paint);
        quad(-road.lane_width - 0.06f, -road.lane_width + 0.06f, z, paint);
      }
      if (edge_lines && road.parking_width[0] > 0) quad(-lanes + 0.05f, -lanes + 0.17f, z, paint);
      if (edge_lines && road.parking_width[1] > 0) quad(lanes - 0.17f, lanes - 0.05f, z, paint);
    }
    // Zebra crossings and stop lines in front of each crossing street.
    for (int o = 0; o < static_cast<int>(scene_.roads.size()); ++o) {
      if (o == r) continue;
      const Road& other = scene_.roads[o];
      const V2 sl = road.project(other.origin);
      if (sl.x() < road.s_begin || sl.x() > road.s_end || std::abs(sl.y()) > 5) continue;
      for (float dir : {-1.0f, 1.0f}) {
        const float sz = sl.x() + dir * (other.corridorOffset(dir > 0 ? 1 : 0) + 2.5f);
        for (float l = -lanes + 0.3f; l < lanes - 0.5f; l += 1.0f) {
          const V2 a = road.point(sz - 1.5f, l), b = road.point(sz + 1.5f, l), c = road.point(sz + 1.5f, l + 0.5f),
                   d = road.point(sz - 1.5f, l + 0.5f);
          m_.addQuad(V3(a.x(), a.y(), 0.006f), V3(b.x(), b.y(), 0.006f), V3(c.x(), c.y(), 0.006f),
                     V3(d.x(), d.y(), 0.006f), paint);
        }
      }
    }
  }

  // ---- frontage: buildings, parks, parking lots, yards ------------------------------------
  void frontage(int r, int side) {
    const Road& road = scene_.roads[r];
    const float sg = side == 0 ? -1.0f : 1.0f;
    const float edge = road.corridorOffset(side);
    float s = road.s_begin;
    while (s < road.s_end) {
      const float len = u(12, 45);
      const float sc = s + len / 2;
      const double veg = p_.vegetation;
      const double x = rng_.uniform();
      if (x < 0.3 + 0.5 * (1.0 - veg))
        buildingRow(r, side, s, std::min(s + len, road.s_end));
      else if (x < 0.4 + 0.5 * (1.0 - veg) + 0.4 * veg)
        green(r, side, s, std::min(s + len, road.s_end));
      else if (x < 0.8)
        parkingLot(r, side, s, std::min(s + len, road.s_end));
      else
        yard(r, side, s, std::min(s + len, road.s_end));
      (void)sc;
      (void)sg;
      (void)edge;
      s += len;
    }
  }

  void building(const Road& road, int side, float s0, float s1, float setback) {
    const float sg = side == 0 ? -1.0f : 1.0f;
    const float w = s1 - s0, depth = u(8, 18);
    const int floors = std::max(1, static_cast<int>(rng_.normalClamped(3.0, 1.8, 1, 8)));
    const float storey = u(2.8, 3.3);
    const float height = floors * storey + u(0.3, 1.2);
    const float sm = (s0 + s1) / 2;
    const float lateral = sg * (road.corridorOffset(side) + setback + depth / 2);
    const V2 c = road.point(sm, lateral);
    const float yaw = road.headingAt(sm);
    Footprint f{c, V2(w / 2, depth / 2), yaw};
    if (!footprintClear(f, -0.02f) || !reserve(f)) return;
    const Eigen::Affine3f pose = poseXYZYaw(c.x(), c.y(), -0.8f, yaw);
    const float albedo = u(0.4, 0.62);
    const auto wall = stuff(kBuilding, albedo);
    const auto glass = stuff(kBuilding, albedo * 0.6f, 0.1f, 0.35f);
    const float zb = 0.8f;  // local z of the ground
    const float fy = -sg * depth / 2, ny = -sg;  // street facade and its outward normal (local y)
    // Main volume, an optional wing (L shape or recess) and the roof.
    if (rng_.chance(0.35) && w > 10) {
      const float cut = u(0.3, 0.6) * w, recess = u(1.0, 3.0);
      m_.addBox(pose, V3(-w / 2, std::min(fy - ny * recess, -fy), 0), V3(-w / 2 + cut, std::max(fy - ny * recess, -fy), zb + height), wall);
      m_.addBox(pose, V3(-w / 2 + cut, -depth / 2, 0), V3(w / 2, depth / 2, zb + height * u(0.7, 1.2)), wall);
    } else {
      m_.addBox(pose, V3(-w / 2, -depth / 2, 0), V3(w / 2, depth / 2, zb + height), wall);
    }
    if (floors <= 2 && rng_.chance(0.5)) {
      const Eigen::Affine3f roof = pose * Eigen::AngleAxisf(kPi / 2, V3::UnitZ());
      m_.addPrism(roof, {V2(-depth / 2, zb + height), V2(depth / 2, zb + height), V2(0, zb + height + u(1.5, 3.5))},
                  -w / 2, w / 2, stuff(kBuilding, albedo * 0.8f));
    }
    // Windows on the street facade (glass: mostly no return), balconies on upper floors.
    const float col = u(2.4, 3.6);
    const bool balconies = floors >= 2 && rng_.chance(0.35);
    const bool shop = rng_.chance(0.4);
    for (float x = -w / 2 + col / 2; x < w / 2 - col / 2; x += col) {
      for (int fl = 0; fl < floors; ++fl) {
        const float z0 = zb + fl * storey + (fl == 0 && shop ? 0.3f : 0.9f), z1 = zb + fl * storey + 2.3f;
        const float hw = fl == 0 && shop ? col / 2 - 0.2f : 0.65f;
        const float yq = fy + ny * 0.03f;
        m_.addQuad(pose * V3(x - hw, yq, z0), pose * V3(x + hw, yq, z0), pose * V3(x + hw, yq, z1),
                   pose * V3(x - hw, yq, z1), glass);
        if (balconies && fl >= 1 && std::fmod(x + w, 2 * col) < col) {
          const float b0 = zb + fl * storey - 0.1f;
          m_.addBox(pose, V3(x - 1.2f, std::min(fy, fy + ny * 1.3f), b0), V3(x + 1.2f, std::max(fy, fy + ny * 1.3f), b0 + 0.2f), wall);
          m_.addBox(pose, V3(x - 1.2f, std::min(fy + ny * 1.25f, fy + ny * 1.3f), b0 + 0.2f),
                    V3(x + 1.2f, std::max(fy + ny * 1.25f, fy + ny * 1.3f), b0 + 1.1f), wall);
        }
      }
    }
  }

  // The town behind the frontage of every street (backdrop.h), last and from its own
  // stream of draws: it fills what the rest left free and leaves the rest of the scene as it
  // would be without it.
  void backdrop() {
    Rng rng(mix64(seed_ ^ 0xBAC4D709ull));
    BackdropSite site;
    site.claim = [this](const V2& centre, const V2& half, float yaw) {
      const Footprint f{centre, half, yaw};
      return footprintClear(f, 0.5f) && reserve(f);
    };
    site.ground = [this](const V2& q) { return groundZ(q); };
    for (const Road& road : scene_.roads) addBackdrop(road, site, rng, m_);
  }

  // Where a street ends, a block of buildings (or a wood) across it closes the view, as
  // the end of a street or a bend does in a real town.
  void endCap(int r, bool at_end) {
    const Road& road = scene_.roads[r];
    if (!at_end && road.s_begin > -5.0f) return;  // T junction: the main street's frontage closes it
    const float depth = u(10, 16);
    const float s = at_end ? road.s_end + depth / 2 + u(0, 4) : road.s_begin - depth / 2 - u(0, 4);
    const float half = std::max(road.corridorOffset(0), road.corridorOffset(1)) + u(8, 25);
    const V2 c = road.point(s, 0);
    const float yaw = road.headingAt(s);
    const Footprint f{c, V2(depth / 2, half), yaw};
    if (!footprintClear(f, 0.0f) || !reserve(f)) return;
    const Eigen::Affine3f pose = poseXYZYaw(c.x(), c.y(), -0.8f, yaw);
    if (rng_.chance(0.7)) {
      m_.addBox(pose, V3(-depth / 2, -half, 0), V3(depth / 2, half, 0.8f + u(6, 20)), stuff(kBuilding, u(0.4, 0.6)));
    } else {
      for (float y = -half; y < half; y += u(3, 6)) treeAt(road.point(s, y), false);
      m_.addBlob(pose, V3(0, 0, 0.8f), V3(depth / 2, half, u(2, 4)), 4, 12, 0.3f, rng_, stuff(kVegetation, u(0.33, 0.48)));
    }
  }

  void buildingRow(int r, int side, float s0, float s1) {
    const Road& road = scene_.roads[r];
    const float setback = rng_.chance(0.4) ? u(0.1, 0.6) : u(1.5, 6.0);
    if (setback > 1.5f && rng_.chance(0.4)) {  // paved front area: sidewalk up to the facades
      const float sg = side == 0 ? -1.0f : 1.0f, e = road.corridorOffset(side);
      const auto walk = stuff(kSidewalk, u(0.38, 0.48));
      for (float s = s0; s < s1 - 0.5f; s += 4.0f) {
        const float t1 = std::min(s + 4.0f, s1);
        if (!footprintClear({road.point((s + t1) / 2, sg * (e + setback / 2)), V2((t1 - s) / 2, setback / 2), road.headingAt(s)}, 0.0f)) continue;
        const V2 a = road.point(s, sg * e), b = road.point(t1, sg * e), c = road.point(t1, sg * (e + setback)), d = road.point(s, sg * (e + setback));
        const float z = road.curb_height;
        m_.addQuad(V3(a.x(), a.y(), z), V3(b.x(), b.y(), z), V3(c.x(), c.y(), z), V3(d.x(), d.y(), z), walk);
      }
    } else if (setback > 1.0f && rng_.chance(0.85)) {
      boundary(road, side, s0, s1, rng_.chance(0.5) ? 0.3f : u(0.3, std::max(0.4f, setback - 1.0f)));
    }
    float s = s0 + u(0, 2);
    while (s < s1 - 6) {
      const float w = std::min(u(8, 28), s1 - s);
      if (w >= 6) building(road, side, s, s + w, setback + (rng_.chance(0.3) ? u(0, 3) : 0.0f));
      const float gap = rng_.chance(0.5) ? u(0, 0.5) : u(1.5, 6);
      if (gap > 1.5f) bush(road.point(s + w + gap / 2, (side == 0 ? -1.0f : 1.0f) * (road.corridorOffset(side) + setback + u(1, 4))), u(0.6, 1.6));
      s += w + gap;
    }
    if (setback > 2.5f && rng_.chance(0.5)) shrubBand(road, side, s0, s1, setback - u(1.2, 2.0), setback - 0.2f);
    if (setback > 1.5f) for (float t = s0 + u(2, 8); t < s1; t += u(8, 18)) tree(road, side, t, setback * 0.5f);
  }

  // A fence, hedge or wall along the outer edge of the sidewalk.
  void boundary(const Road& road, int side, float s0, float s1, float depth) {
    const float sg = side == 0 ? -1.0f : 1.0f;
    const float lat = sg * (road.corridorOffset(side) + depth);
    const double pick = rng_.uniform();
    const int kind = pick < 0.35 ? 0 : (pick < 0.88 ? 1 : 2);
    const float h = kind == 1 ? (rng_.chance(0.25) ? u(1.8, 3.0) : u(0.7, 1.7)) : u(0.9, 2.0);
    const auto t = kind == 0 ? stuff(kFence, u(0.3, 0.5), 0.05f, 0.3f)
                             : (kind == 1 ? stuff(kVegetation, u(0.35, 0.5)) : stuff(kOtherStructure, u(0.35, 0.5)));
    const float step = 4.5f;
    for (float s = s0; s < s1 - 0.5f; s += step) {
      const float sm = s + std::min(step, s1 - s) / 2, half = std::min(step, s1 - s) / 2;
      const V2 c = road.point(sm, lat);
      const Footprint f{c, V2(half, 0.2f), road.headingAt(sm)};
      if (!footprintClear(f, -0.02f) || !free(f)) continue;
      const float z = groundZ(c);
      const Eigen::Affine3f pose = poseXYZYaw(c.x(), c.y(), z, road.headingAt(sm));
      if (kind == 1) {  // hedge: an irregular elongated blob per segment
        const float hk = h * u(0.85, 1.15);
        m_.addBlob(pose, V3(0, 0, hk / 2 - 0.1f), V3(half + 0.4f, u(0.4, 0.7), hk / 2 + 0.1f), 4, 8, 0.25f, rng_, t);
      } else {
        m_.addBox(pose, V3(-half, -0.04f, -0.1f), V3(half, 0.04f, h), t);
        if (kind == 0) m_.addBar(pose, V3(-half, 0, -0.1f), V3(-half, 0, h + 0.05f), 0.04f, 4, stuff(kFence, 0.35f));
      }
    }
  }

  // A band of shrubs (vegetation) between depths d0 and d1 behind the sidewalk: the dense
  // low plants that line most residential streets.
  void shrubBand(const Road& road, int side, float s0, float s1, float d0, float d1) {
    const float sg = side == 0 ? -1.0f : 1.0f;
    const auto leaves = stuff(kVegetation, u(0.33, 0.48), 0.03f, 0.1f);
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

  void tree(const Road& road, int side, float s, float depth) {
    const float sg = side == 0 ? -1.0f : 1.0f;
    const V2 c = road.point(s, sg * (road.corridorOffset(side) + depth));
    treeAt(c, false);
  }

  void treeAt(const V2& c, bool on_sidewalk) {
    const float trunk_r = u(0.08, 0.25);
    const Footprint f{c, V2(trunk_r + 0.2f, trunk_r + 0.2f), 0.0f};
    if (!free(f) || (!on_sidewalk && inCorridor(c, -1, 0.2f))) return;
    occupied_.push_back(f);
    const float z = on_sidewalk ? scene_.roads[0].curb_height : groundZ(c);
    const float crown_base = rng_.chance(0.5) ? u(0.6, 1.8) : u(1.8, 3.5), crown_h = u(3.0, 8.0), crown_r = u(1.8, 4.5);
    const Eigen::Affine3f pose = poseXYZYaw(c.x(), c.y(), z, u(0, 6.28));
    m_.addBar(pose, V3(0, 0, -0.2f), V3(0, 0, crown_base + crown_h * 0.4f), trunk_r, 7, stuff(kTrunk, u(0.3, 0.42)));
    const auto leaves = stuff(kVegetation, u(0.33, 0.48), 0.03f, 0.15f);
    m_.addBlob(pose, V3(0, 0, crown_base + crown_h / 2), V3(crown_r, crown_r * u(0.8, 1.2), crown_h / 2), 5, 9, 0.45f,
               rng_, leaves);
    if (rng_.chance(0.4))  // a second lobe makes crowns irregular
      m_.addBlob(pose, V3(u(-1, 1) * crown_r * 0.5f, u(-1, 1) * crown_r * 0.5f, crown_base + crown_h * 0.7f),
                 V3(crown_r * 0.6f, crown_r * 0.6f, crown_h * 0.35f), 5, 8, 0.4f, rng_, leaves);
  }

  void bush(const V2& c, float size) {
    const Footprint f{c, V2(size, size), 0.0f};
    if (!free(f) || inCorridor(c, -1, 0.2f + size)) return;
    occupied_.push_back(f);
    const Eigen::Affine3f pose = poseXYZYaw(c.x(), c.y(), groundZ(c), u(0, 6.28));
    m_.addBlob(pose, V3(0, 0, size * 0.5f), V3(size, size * u(0.6, 1.0), size * u(0.5, 0.9)), 4, 7, 0.4f, rng_,
               stuff(kVegetation, u(0.33, 0.48)));
  }

  void green(int r, int side, float s0, float s1) {
    const Road& road = scene_.roads[r];
    const float sg = side == 0 ? -1.0f : 1.0f;
    const float edge = road.corridorOffset(side);
    if (rng_.chance(0.6)) {
      const float d0 = u(0.3, 2.0);
      shrubBand(road, side, s0, s1, d0, d0 + u(1.0, 4.0));
    } else if (rng_.chance(0.9)) {
      boundary(road, side, s0, s1, rng_.chance(0.6) ? 0.4f : u(0.4, 4.0));
    }
    const int trees = static_cast<int>((s1 - s0) * u(0.15, 0.45));
    for (int i = 0; i < trees; ++i) {
      const float s = u(s0, s1), d = u(1.5, 28);
      treeAt(road.point(s, sg * (edge + d)), false);
    }
    const int bushes = static_cast<int>((s1 - s0) * u(0.2, 0.6));
    for (int i = 0; i < bushes; ++i) bush(road.point(u(s0, s1), sg * (edge + u(0.8, 15))), u(0.5, 2.0));
    // Distant backdrop: a row of trees or buildings far back closes the view.
    if (rng_.chance(0.6)) for (float s = s0; s < s1; s += u(5, 10)) treeAt(road.point(s, sg * (edge + u(25, 35))), false);
    else building(road, side, s0 + 1, s1 - 1, u(25, 35));
    if (rng_.chance(0.25)) clutter(road.point(u(s0, s1), sg * (edge + u(2, 10))), road.headingAt(s0));
  }

  void parkingLot(int r, int side, float s0, float s1) {
    const Road& road = scene_.roads[r];
    const float sg = side == 0 ? -1.0f : 1.0f;
    const float edge = road.corridorOffset(side);
    const float depth = u(12, 28);
    const float sm = (s0 + s1) / 2;
    const V2 c = road.point(sm, sg * (edge + depth / 2 + 0.2f));
    const Footprint lot{c, V2((s1 - s0) / 2, depth / 2), road.headingAt(sm)};
    if (!footprintClear(lot, 0.0f)) {
      green(r, side, s0, s1);
      return;
    }
    const float z = road.curb_height + 0.015f;
    const auto surface = stuff(kParking, u(0.36, 0.46));
    const Eigen::Affine3f pose = poseXYZYaw(c.x(), c.y(), 0, road.headingAt(sm));
    m_.addGroundRect(pose, -(s1 - s0) / 2, -depth / 2, (s1 - s0) / 2, depth / 2, z, surface);
    // Rows of cars parked side by side with small gaps (crowded scenes).
    const double crowd = p_.crowdedness;
    for (float row : {3.0f, depth - 3.0f}) {
      if (row > depth - 2.5f && depth < 14) continue;
      float s = s0 + u(0.3, 2.0);
      while (s < s1 - 2.0f) {
        ThingSize size = sampleCarSize(static_cast<CarBody>(rng_.uniformInt(0, 3)), rng_);
        const float gap = static_cast<float>(0.25 + rng_.uniform() * (1.4 - crowd));
        if (rng_.chance(0.5 * p_.thing_density)) {
          const float lat = sg * (edge + row);
          const V2 q = road.point(s + size.width / 2, lat);
          const float yaw = road.headingAt(s) + kPi / 2 + (rng_.chance(0.5) ? kPi : 0.0f) + u(-0.06, 0.06);
          const Footprint f{q, V2(size.length / 2, size.width / 2), yaw};
          if (reserve(f)) {
            ThingLabel label{kCar, newInstance(), carAlbedo()};
            addCar(m_, poseXYZYaw(q.x(), q.y(), z, yaw), size, static_cast<CarBody>(rng_.uniformInt(0, 3)), label, rng_);
          }
        }
        s += size.width + gap;
      }
    }
  }

  void yard(int r, int side, float s0, float s1) {
    const Road& road = scene_.roads[r];
    const float sg = side == 0 ? -1.0f : 1.0f;
    const float edge = road.corridorOffset(side);
    boundary(road, side, s0, s1, 0.3f);
    const float depth = u(8, 20);
    const float sm = (s0 + s1) / 2;
    const V2 c = road.point(sm, sg * (edge + 0.8f + depth / 2));
    const Footprint f{c, V2((s1 - s0) / 2, depth / 2), road.headingAt(sm)};
    if (footprintClear(f, 0.0f)) {
      const Eigen::Affine3f pose = poseXYZYaw(c.x(), c.y(), 0, road.headingAt(sm));
      m_.addGroundRect(pose, -(s1 - s0) / 2, -depth / 2, (s1 - s0) / 2, depth / 2, road.curb_height + 0.02f,
                       stuff(kOtherGround, u(0.3, 0.45)));
      // A shed or container (other-structure) and some clutter.
      const float w = u(2.5, 6), d = u(2, 4);
      const Footprint shed{c, V2(w / 2, d / 2), road.headingAt(sm)};
      if (reserve(shed)) m_.addBox(pose, V3(-w / 2, -d / 2, 0), V3(w / 2, d / 2, u(2.2, 3.2)), stuff(kOtherStructure, u(0.3, 0.5)));
    }
    for (int i = rng_.uniformInt(1, 4); i > 0; --i) clutter(road.point(u(s0, s1), sg * (edge + u(1.5, depth))), road.headingAt(s0));
    building(road, side, s0 + 1, s1 - 1, depth + u(1, 4));
  }

  // other-object: bins, boxes, benches, electrical cabinets.
  void clutter(const V2& c, float yaw) {
    const float w = u(0.4, 1.6), d = u(0.4, 0.9), h = u(0.6, 1.5);
    const Footprint f{c, V2(w / 2, d / 2), yaw};
    if (!free(f) || inCarriage(c, -1, 0.3f)) return;
    occupied_.push_back(f);
    const float z = inCorridor(c, -1, 0.0f) ? scene_.roads[0].curb_height : groundZ(c);
    // Some clutter is unlabeled in SemanticKITTI too (objects the annotators could not name).
    m_.addBox(poseXYZYaw(c.x(), c.y(), z, yaw), V3(-w / 2, -d / 2, 0), V3(w / 2, d / 2, h),
              stuff(rng_.chance(0.35) ? kUnlabeled : kOtherObject, u(0.25, 0.45)));
  }

  // ---- sidewalk furniture ---------------------------------------------------------------
  void furniture(int r, int side) {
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
        if (onWalk(s, lat)) treeAt(road.point(s, lat), true);
      }
    }
    // Bollards, bins, benches, bus shelters, parked bicycles and motorcycles.
    for (float s = road.s_begin + u(0, 20); s < road.s_end; s += u(8, 30)) {
      const float lat = sg * (road.walkOffset(side) + u(0.4, std::max(0.5f, walk - 0.4f)));
      if (!onWalk(s, lat)) continue;
      const double x = rng_.uniform();
      if (x < 0.35) {
        clutter(road.point(s, lat), road.headingAt(s));
      } else if (x < 0.55) {
        bicycleRack(road, s, sg * (road.corridorOffset(side) - 0.9f), side);
      } else if (x < 0.62 && walk > 2.5f) {
        shelter(road, s, side);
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

  void bicycleRack(const Road& road, float s, float lat, int side) {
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

  void shelter(const Road& road, float s, int side) {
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

  void intersectionFurniture() {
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

  // ---- things on the road ---------------------------------------------------------------
  float carAlbedo() { return rng_.chance(0.3) ? u(0.04, 0.12) : u(0.12, 0.35); }

  void parkedRow(int r, int side) {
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
        const Eigen::Affine3f pose = poseXYZYaw(c.x(), c.y(), 0, yaw);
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
          personAt(road.point(sm + u(-1.5, 1.5), lat + side_off), road.headingAt(sm) + u(-3, 3), r, false, 0, 0);
        }
      }
      s += size.length + gap;
    }
  }

  void roadUsers(int r) {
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

  // At a crossing: cars queued on the side street waiting to enter, and people on the
  // zebra crossings of the main street.
  void intersectionTraffic(int r) {
    if (p_.thing_density <= 0.0) return;
    const Road& main = scene_.roads[0];
    const Road& cross = scene_.roads[r];
    const float sc = main.project(cross.origin).x();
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
        addCar(m_, poseXYZYaw(c.x(), c.y(), 0, yaw), size, body, {kCar, newInstance(), carAlbedo()}, rng_);
        s -= static_cast<float>(dir) * (size.length + u(0.8, 2.5));
      }
    }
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
        personAt(cross.point(s_cross, lat), cross.headingAt(s_cross), r, true, s_cross, lat, speed);
      }
    }
  }

  static TriangleMesh rotated(const TriangleMesh& mesh) {
    TriangleMesh out;
    out.append(mesh, poseXYZYaw(0, 0, 0, kPi));
    return out;
  }

  // Persons: alone or in groups on sidewalks, standing or walking along.
  void pedestrians(int r, int side) {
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
      const float speed = walking ? u(0.8, 1.7) * (rng_.chance(0.5) ? 1.0f : -1.0f) : 0.0f;
      const float spacing = static_cast<float>(0.45 + 0.5 * (1.0 - p_.crowdedness) * rng_.uniform());
      for (int k = 0; k < size; ++k) {
        const float ds = (k % 2) * spacing * u(0.8, 1.2) + (k / 2) * spacing * 1.2f;
        const float dl = (k % 2 == 0 ? 0.0f : 1.0f) * u(-0.4, 0.4);
        const float latk = std::clamp(lat + dl + (k / 2) * sg * 0.1f, sg > 0 ? road.walkOffset(1) + 0.3f : -road.corridorOffset(0) + 0.3f,
                                      sg > 0 ? road.corridorOffset(1) - 0.3f : -road.walkOffset(0) - 0.3f);
        personAt(road.point(s + ds, latk), road.headingAt(s) + (speed < 0 ? kPi : 0.0f) + u(-0.3, 0.3), r, walking, s + ds,
                 latk, speed);
      }
    }
  }

  void personAt(const V2& c, float yaw, int r, bool walking, float s, float lat, float speed = 0.0f) {
    if (!reserve({c, V2(0.22f, 0.22f), yaw})) return;
    const float height = static_cast<float>(rng_.normalClamped(1.72, 0.1, 1.2, 2.0));
    const float z = inCarriage(c, -1, -0.05f) ? 0.0f : scene_.roads[r].curb_height;
    if (walking) {
      MovingThing thing;
      thing.road = r;
      thing.s = s;
      thing.lateral = lat;
      thing.speed = speed;
      addPerson(thing.mesh, poseXYZYaw(0, 0, z, speed < 0 ? kPi : 0.0f), height, u(0.3, 1.0), {kMovingPerson, newInstance(), u(0.15, 0.4)},
                rng_);
      scene_.moving.push_back(std::move(thing));
    } else {
      addPerson(m_, poseXYZYaw(c.x(), c.y(), z, yaw), height, u(0, 0.4), {kPerson, newInstance(), u(0.15, 0.4)}, rng_);
    }
  }

  const SceneParams& p_;
  std::uint64_t seed_;
  Rng rng_;
  Scene& scene_;
  TriangleMesh& m_;
  float ego_travel_;
  int next_instance_ = 1;
  std::vector<Footprint> occupied_;
  float rise_start_ = 5, rise_grade_ = 0, rise_max_ = 0;
  float hill_amp_[3] = {}, hill_fx_[3] = {}, hill_fy_[3] = {}, hill_ph_[3] = {};
};

}  // namespace

void SceneParams::validate() const {
  auto check = [](bool ok, const std::string& what) {
    if (!ok) throw Error("simulator scene parameter " + what);
  };
  check(thing_density >= 0.0 && thing_density <= 10.0, "thing_density must be in [0, 10]");
  check(crowdedness >= 0.0 && crowdedness <= 1.0, "crowdedness must be in [0, 1]");
  check(vegetation >= 0.0 && vegetation <= 1.0, "vegetation must be in [0, 1]");
  check(moving_share >= 0.0 && moving_share <= 1.0, "moving_share must be in [0, 1]");
  check(intersection_probability >= 0.0 && intersection_probability <= 1.0, "intersection_probability must be in [0, 1]");
  check(curve_probability >= 0.0 && curve_probability <= 1.0, "curve_probability must be in [0, 1]");
  check(extent >= 20.0 && extent <= 1000.0, "extent must be in [20, 1000] metres");
}

Eigen::Affine3f MovingThing::poseAt(const std::vector<Road>& roads, double t) const {
  const Road& path = roads[static_cast<std::size_t>(road)];
  const float st = s + static_cast<float>(speed * t);
  const Eigen::Vector2f q = path.point(st, lateral);
  return poseXYZYaw(q.x(), q.y(), 0.0f, path.headingAt(st));
}

Eigen::Affine3f Scene::egoPoseAt(double t) const {
  const Road& road = roads.front();
  const float s = static_cast<float>(ego_speed * t);
  const Eigen::Vector2f q = road.point(s, ego_lateral);
  return poseXYZYaw(q.x(), q.y(), 0.0f, road.headingAt(s));
}

Scene generateScene(const SceneParams& params, std::uint64_t seed, double ego_speed, double ego_travel) {
  params.validate();
  Scene scene;
  SceneBuilder(params, seed, ego_speed, ego_travel, scene).build();
  return scene;
}

}  // namespace pcl_smac::sim
