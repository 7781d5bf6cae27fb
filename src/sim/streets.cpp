#include "streets.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace pcl_smac::sim::detail {
namespace {

constexpr CrossSectionOdds kEgoStreet{0.15, 0.45, 2.5, 1.6, 0.25, 0.6, 2.2};
constexpr CrossSectionOdds kCrossStreet{0.2, 0.5, 2.4, 1.8, 0.3, 0.8, 2.5};

}  // namespace

void Streets::drawCrossSection(Road& road, const CrossSectionOdds& odds) {
  road.lanes_per_direction = rng_.chance(odds.two_lanes) ? 2 : 1;
  road.lane_width = u(2.8, 3.5);
  for (int side = 0; side < 2; ++side) {
    road.parking_width[side] = rng_.chance(odds.parking_chance) ? u(2.0, odds.parking_max) : 0.0f;
    road.sidewalk_width[side] = u(odds.sidewalk_min, 4.0);
    road.verge_width[side] = rng_.chance(odds.verge_chance) ? u(odds.verge_min, odds.verge_max) : 0.0f;
  }
}

void Streets::layOutRoads() {
  const float extent = static_cast<float>(p_.extent);
  Road main;
  drawCrossSection(main, kEgoStreet);
  if (layout_.terraced)
    for (int side = 0; side < 2; ++side) {
      main.sidewalk_width[side] = u(1.5, 2.5);
      main.verge_width[side] = 0.0f;
    }
  main.curb_height = u(p_.curb_height_min, 0.16);
  if (rng_.chance(p_.curve_probability)) {
    const float turn = rng_.chance(0.5) ? 1.f : -1.f;
    main.curvature = turn / u(60, 250);
  }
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
    drawCrossSection(cross, kCrossStreet);
    cross.curb_height = main.curb_height;
    cross.origin = main.point(sc, 0.0f);
    cross.heading = main.headingAt(sc) + kPi / 2 + u(-0.25, 0.25);
    cross.s_begin = rng_.chance(0.3) ? -1.0f : -extent * 0.8f;  // sometimes a T junction
    cross.s_end = extent * 0.8f;
    scene_.roads.push_back(cross);
  }
  // Each street's camber, from its own stream: the other draws stay as they were.
  constexpr std::uint64_t kCamberStream = 0xCA3B;
  Rng camber = rng_.fork(kCamberStream);
  for (Road& road : scene_.roads) {
    const float crossfall = static_cast<float>(camber.uniform(0.3, 1.0) * p_.road_crossfall);
    road.crown = std::min(0.12f, crossfall * road.lanesHalfWidth());
  }
}

void Streets::drawTerrainProfile() {
  TerrainProfile& t = layout_.terrain;
  const int kind = rng_.uniformInt(0, 3);
  t.rise_start = u(2, 10);
  t.rise_grade = kind == 1 ? u(0.1, 0.45) : (kind == 2 ? -u(0.05, 0.15) : 0.0f);
  t.rise_max = kind == 1 ? u(1, 4) : 0.6f;
  for (int k = 0; k < 3; ++k) {
    t.hill_amp[k] = u(0.05, 0.35);
    t.hill_fx[k] = u(0.01, 0.08);
    t.hill_fy[k] = u(0.01, 0.08);
    t.hill_ph[k] = u(0, 6.28);
  }
}

void Streets::addRoadSurface(int r) {
  const Road& road = scene_.roads[r];
  const auto asphalt = stuff(kRoad, u(0.27, 0.34));
  const auto parking = stuff(kParking, u(0.36, 0.46));
  const auto walk = stuff(kSidewalk, u(0.38, 0.48));
  const auto paint = stuff(kLaneMarking, u(0.55, 0.7));
  const auto verge = grass(u(0.36, 0.46));
  const float ds = std::abs(road.curvature) > 0 ? 2.0f : 4.0f;
  const float curb = road.curb_height;
  const float lanes = road.lanesHalfWidth();
  const bool dashed_centre = rng_.chance(0.6);
  const bool centre_line = rng_.chance(0.75), edge_lines = rng_.chance(0.4);
  // Whether each side's parking strip is marked: its own stream, so the rest stays the same.
  constexpr std::uint64_t kParkingMarkStream = 0x9A4C;
  Rng marks = rng_.fork(kParkingMarkStream);
  bool marked[2];
  for (bool& m : marked) m = marks.chance(p_.marked_parking_share);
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
    // A strip from l0 to l1 whose height follows the camber (linear between the two edges).
    auto cambered = [&](float l0, float l1, float lift, std::uint32_t t) {
      const float zr = 0.001f * static_cast<float>(r) + lift;
      const float z0 = road.surfaceZ(l0) + zr, z1 = road.surfaceZ(l1) + zr;
      const V2 a = road.point(s, l0), b = road.point(s1, l0), c = road.point(s1, l1), d = road.point(s, l1);
      m_.addQuad(V3(a.x(), a.y(), z0), V3(b.x(), b.y(), z0), V3(c.x(), c.y(), z1), V3(d.x(), d.y(), z1), t);
    };
    auto vertical = [&](float l, float z0, float z1, std::uint32_t t) {
      const V2 a = road.point(s, l), b = road.point(s1, l);
      m_.addQuad(V3(a.x(), a.y(), z0), V3(b.x(), b.y(), z0), V3(b.x(), b.y(), z1), V3(a.x(), a.y(), z1), t);
    };
    cambered(-lanes, 0.0f, 0.0f, asphalt);
    cambered(0.0f, lanes, 0.0f, asphalt);
    for (int side = 0; side < 2; ++side) {
      const float sg = side == 0 ? -1.0f : 1.0f;
      const V2 mid_parking = road.point(sm, sg * (lanes + road.parking_width[side] / 2));
      if (road.parking_width[side] > 0)
        quad(sg * lanes, sg * road.curbOffset(side), 0.0f, !marked[side] || inCarriage(mid_parking, r, 0.0f) ? asphalt : parking);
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
    if (centre_line && (!dashed_centre || dash_on)) {
      cambered(-0.06f, 0.0f, z, paint);
      cambered(0.0f, 0.06f, z, paint);
    }
    if (road.lanes_per_direction == 2 && dash_on) {
      cambered(road.lane_width - 0.06f, road.lane_width + 0.06f, z, paint);
      cambered(-road.lane_width - 0.06f, -road.lane_width + 0.06f, z, paint);
    }
    if (edge_lines && marked[0] && road.parking_width[0] > 0) cambered(-lanes + 0.05f, -lanes + 0.17f, z, paint);
    if (edge_lines && marked[1] && road.parking_width[1] > 0) cambered(lanes - 0.17f, lanes - 0.05f, z, paint);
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
        const float za = road.surfaceZ(l) + 0.006f, zc = road.surfaceZ(l + 0.5f) + 0.006f;
        m_.addQuad(V3(a.x(), a.y(), za), V3(b.x(), b.y(), za), V3(c.x(), c.y(), zc), V3(d.x(), d.y(), zc), paint);
      }
    }
  }
}

void Streets::addTerrain() {
  const float e = static_cast<float>(p_.extent) + 10.0f;
  const V2 a = scene_.roads[0].point(scene_.roads[0].s_end, 0);
  const float x0 = std::min(-e, a.x() - e * 0.5f), x1 = std::max(e, a.x() + e * 0.5f);
  const float y0 = std::min(-e, a.y() - e * 0.5f), y1 = std::max(e, a.y() + e * 0.5f);
  const int nx = std::max(8, static_cast<int>((x1 - x0) / 3.5f)), ny = std::max(8, static_cast<int>((y1 - y0) / 3.5f));
  const auto grass = this->grass(u(0.36, 0.46));
  m_.addHeightField(x0, y0, x1, y1, nx, ny, [this](float x, float y) { return layout_.terrain.height(scene_.roads, x, y); }, grass);
}

}  // namespace pcl_smac::sim::detail
