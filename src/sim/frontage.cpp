#include "frontage.h"

#include <algorithm>
#include <cmath>

#include "pcl_smac/sim/thing_models.h"

#include "backdrop.h"

namespace pcl_smac::sim::detail {

void Frontage::addSide(int r, int side) {
  const Road& road = scene_.roads[r];
  if (r == 0 && layout_.terraced) {
    terrace(r, side);
    return;
  }
  float s = road.s_begin;
  while (s < road.s_end) {
    const float len = u(12, 45);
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
    s += len;
  }
}

void Frontage::addEndCap(int r, bool at_end) {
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
    const auto wall = stuff(kBuilding, u(0.4, 0.6));
    m_.addBox(pose, V3(-depth / 2, -half, 0), V3(depth / 2, half, 0.8f + u(6, 20)), wall);
  } else {
    for (float y = -half; y < half; y += u(3, 6)) vegetation_.addTree(road.point(s, y), false);
    const auto leaves = foliage(u(0.33, 0.48));
    m_.addBlob(pose, V3(0, 0, 0.8f), V3(depth / 2, half, u(2, 4)), 4, 12, 0.3f, rng_, leaves);
  }
}

void Frontage::addTownBehind() {
  Rng rng(mix64(layout_.seed ^ 0xBAC4D709ull));
  BackdropSite site;
  site.claim = [this](const V2& centre, const V2& half, float yaw) {
    const Footprint f{centre, half, yaw};
    return footprintClear(f, 0.5f) && reserve(f);
  };
  site.ground = [this](const V2& q) { return groundZ(q); };
  site.foliage_depth_scatter = static_cast<float>(p_.foliage_depth_scatter);
  site.wall_speckle = static_cast<float>(p_.facade_remission_speckle);
  site.bark_speckle = static_cast<float>(p_.bark_remission_speckle);
  site.foliage_speckle = static_cast<float>(p_.foliage_remission_speckle);
  for (const Road& road : scene_.roads) addBackdrop(road, site, rng, m_);
}

void Frontage::buildingRow(int r, int side, float s0, float s1) {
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
    if (gap > 1.5f) {
      const float size = u(0.6, 1.6), depth = u(1, 4);
      vegetation_.addBush(road.point(s + w + gap / 2, (side == 0 ? -1.0f : 1.0f) * (road.corridorOffset(side) + setback + depth)), size);
    }
    s += w + gap;
  }
  if (setback > 2.5f && rng_.chance(0.5)) vegetation_.addShrubBand(road, side, s0, s1, setback - u(1.2, 2.0), setback - 0.2f);
  if (setback > 1.5f) for (float t = s0 + u(2, 8); t < s1; t += u(8, 18)) vegetation_.addTreeBehindSidewalk(road, side, t, setback * 0.5f);
}

void Frontage::terrace(int r, int side) {
  const Road& road = scene_.roads[r];
  // On a curve, narrower buildings pulled back by their chord's sagitta follow the street.
  const float kappa = std::abs(road.curvature);
  const float w_max = kappa > 0 ? std::clamp(std::sqrt(8.0f * 0.2f / kappa), 6.0f, 22.0f) : 22.0f;
  float s = road.s_begin + u(0, 2);
  while (s < road.s_end - 6) {
    const float w = std::min(u(6, w_max), road.s_end - s);
    if (w >= 6) building(road, side, s, s + w, u(0.0, 0.3) + w * w * kappa / 8.0f);
    // Mostly wall to wall; now and then a passage or a gateway with a bush behind.
    const float gap = rng_.chance(0.85) ? u(0, 0.2) : u(1.5, 4);
    if (gap > 1.5f) vegetation_.addBush(road.point(s + w + gap / 2, (side == 0 ? -1.0f : 1.0f) * (road.corridorOffset(side) + u(2, 5))), u(0.6, 1.6));
    s += w + gap;
  }
}

void Frontage::building(const Road& road, int side, float s0, float s1, float setback) {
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
  const bool l_shaped = rng_.chance(0.35) && w > 10;
  if (l_shaped) {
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
  if (p_.facade_relief && !l_shaped) {
    FacadeGrid grid{w, fy, ny, zb, height, floors, storey, col, shop};
    facadeRelief(pose, grid, wall);
  }
}

void Frontage::facadeRelief(const Eigen::Affine3f& pose, const FacadeGrid& g, std::uint32_t wall) {
  // Its own stream (forked, not drawn from): the scene's other draws stay as they were.
  constexpr std::uint64_t kFacadeReliefStream = 0xFACADE;
  Rng r = rng_.fork(kFacadeReliefStream);
  const auto ru = [&r](double a, double b) { return static_cast<float>(r.uniform(a, b)); };
  // A slab proud of the facade by `proud` metres, between x0..x1 and z0..z1 (local frame).
  const auto slab = [&](float x0, float x1, float z0, float z1, float proud) {
    const float y0 = g.fy, y1 = g.fy + g.ny * proud;
    m_.addBox(pose, V3(x0, std::min(y0, y1), z0), V3(x1, std::max(y0, y1), z1), wall);
  };
  const float x_lo = -g.w / 2, x_hi = g.w / 2;
  if (r.chance(0.5)) slab(x_lo, x_hi, g.zb - 0.3f, g.zb + ru(0.4, 1.0), ru(0.04, 0.12));  // plinth
  if (r.chance(0.5)) {  // string courses at the floor lines and a cornice under the roof line
    const float band = ru(0.15, 0.35), proud = ru(0.08, 0.25);
    for (int fl = 1; fl <= g.floors; ++fl) {
      const float z = fl == g.floors ? g.zb + g.height - band : g.zb + fl * g.storey - 0.1f;
      slab(x_lo, x_hi, z, z + band, fl == g.floors ? proud * 1.5f : proud);
    }
  }
  const bool sills = r.chance(0.6), pilasters = r.chance(0.3);
  const float sill_proud = ru(0.06, 0.15), sill_extra = ru(0.05, 0.15);
  const float pilaster_half = ru(0.12, 0.25), pilaster_proud = ru(0.08, 0.25);
  for (float x = x_lo + g.col / 2; x < x_hi - g.col / 2; x += g.col) {
    if (sills)
      for (int fl = g.shop ? 1 : 0; fl < g.floors; ++fl) {
        const float z = g.zb + fl * g.storey + 0.9f;
        slab(x - 0.65f - sill_extra, x + 0.65f + sill_extra, z - 0.07f, z, sill_proud);
      }
    if (pilasters) {
      const float xb = x + g.col / 2;  // between this window column and the next
      if (xb < x_hi - 0.3f) slab(xb - pilaster_half, xb + pilaster_half, g.zb - 0.3f, g.zb + g.height, pilaster_proud);
    }
  }
}

void Frontage::boundary(const Road& road, int side, float s0, float s1, float depth) {
  const float sg = side == 0 ? -1.0f : 1.0f;
  const float lat = sg * (road.corridorOffset(side) + depth);
  const double pick = rng_.uniform();
  const int kind = pick < 0.35 ? 0 : (pick < 0.88 ? 1 : 2);
  const float h = kind == 1 ? (rng_.chance(0.25) ? u(1.8, 3.0) : u(0.7, 1.7)) : u(0.9, 2.0);
  const auto t = kind == 0 ? stuff(kFence, u(0.3, 0.5), 0.05f, 0.3f)
                           : (kind == 1 ? foliage(u(0.35, 0.5)) : stuff(kOtherStructure, u(0.35, 0.5)));
  // Whether this fence is a low railing (SceneParams::low_fence_share), and its shape: from
  // their own stream, so that every other draw of the scene stays as it was.
  constexpr std::uint64_t kLowFenceStream = 0x7A11;
  Rng railing_rng = rng_.fork(kLowFenceStream);
  const bool railing = kind == 0 && railing_rng.uniform() < p_.low_fence_share;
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
    } else if (railing) {
      lowRailing(pose, half, railing_rng);
    } else {
      m_.addBox(pose, V3(-half, -0.04f, -0.1f), V3(half, 0.04f, h), t);
      if (kind == 0) m_.addBar(pose, V3(-half, 0, -0.1f), V3(-half, 0, h + 0.05f), 0.04f, 4, stuff(kFence, 0.35f));
    }
  }
}

void Frontage::lowRailing(const Eigen::Affine3f& pose, float half, Rng& r) {
  const auto ru = [&r](double a, double b) { return static_cast<float>(r.uniform(a, b)); };
  const float h = ru(0.5, 1.1), post_radius = ru(0.025, 0.05), rail_radius = ru(0.02, 0.04);
  const std::uint32_t metal = stuff(kFence, ru(0.25, 0.45));
  // Posts at both ends and every 1.2-2.5 m between.
  const int bays = std::max(1, static_cast<int>(std::round(2 * half / ru(1.2, 2.5))));
  for (int i = 0; i <= bays; ++i) {
    const float x = -half + 2 * half * static_cast<float>(i) / static_cast<float>(bays);
    m_.addBar(pose, V3(x, 0, -0.1f), V3(x, 0, h + 0.03f), post_radius, 4, metal);
  }
  // A top rail, and below it a mid and a kick rail, or balusters, or a mesh panel.
  m_.addBar(pose, V3(-half, 0, h), V3(half, 0, h), rail_radius, 4, metal);
  const double infill = r.uniform();
  if (infill < 0.3) {
    m_.addBar(pose, V3(-half, 0, h * 0.5f), V3(half, 0, h * 0.5f), rail_radius, 4, metal);
    m_.addBar(pose, V3(-half, 0, 0.1f), V3(half, 0, 0.1f), rail_radius, 4, metal);
  } else if (infill < 0.6) {
    const float pitch = ru(0.1, 0.2), radius = ru(0.008, 0.015);
    m_.addBar(pose, V3(-half, 0, 0.1f), V3(half, 0, 0.1f), rail_radius, 4, metal);
    for (float x = -half + pitch; x < half - pitch / 2; x += pitch)
      m_.addBar(pose, V3(x, 0, 0.1f), V3(x, 0, h), radius, 3, metal);
  } else {
    m_.addBox(pose, V3(-half, -0.01f, 0.05f), V3(half, 0.01f, h), stuff(kFence, ru(0.25, 0.45), 0.05f, ru(0.1, 0.5)));
  }
}

void Frontage::green(int r, int side, float s0, float s1) {
  const Road& road = scene_.roads[r];
  const float sg = side == 0 ? -1.0f : 1.0f;
  const float edge = road.corridorOffset(side);
  if (rng_.chance(0.6)) {
    const float d0 = u(0.3, 2.0);
    vegetation_.addShrubBand(road, side, s0, s1, d0, d0 + u(1.0, 4.0));
  } else if (rng_.chance(0.9)) {
    boundary(road, side, s0, s1, rng_.chance(0.6) ? 0.4f : u(0.4, 4.0));
  }
  const int trees = static_cast<int>((s1 - s0) * u(0.15, 0.45));
  for (int i = 0; i < trees; ++i) {
    const float s = u(s0, s1), d = u(1.5, 28);
    vegetation_.addTree(road.point(s, sg * (edge + d)), false);
  }
  const int bushes = static_cast<int>((s1 - s0) * u(0.2, 0.6));
  for (int i = 0; i < bushes; ++i) {
    const float size = u(0.5, 2.0), depth = u(0.8, 15), s = u(s0, s1);
    vegetation_.addBush(road.point(s, sg * (edge + depth)), size);
  }
  // Distant backdrop: a row of trees or buildings far back closes the view.
  if (rng_.chance(0.6)) for (float s = s0; s < s1; s += u(5, 10)) vegetation_.addTree(road.point(s, sg * (edge + u(25, 35))), false);
  else building(road, side, s0 + 1, s1 - 1, u(25, 35));
  if (rng_.chance(0.25)) {
    const float depth = u(2, 10), s = u(s0, s1);
    furniture_.addClutter(road.point(s, sg * (edge + depth)), road.headingAt(s0));
  }
}

void Frontage::parkingLot(int r, int side, float s0, float s1) {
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
        const float facing = rng_.chance(0.5) ? kPi : 0.0f;
        const float yaw = road.headingAt(s) + kPi / 2 + facing + u(-0.06, 0.06);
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

void Frontage::yard(int r, int side, float s0, float s1) {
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
    if (reserve(shed)) {
      const auto walls = stuff(kOtherStructure, u(0.3, 0.5));
      m_.addBox(pose, V3(-w / 2, -d / 2, 0), V3(w / 2, d / 2, u(2.2, 3.2)), walls);
    }
  }
  for (int i = rng_.uniformInt(1, 4); i > 0; --i) {
    const float back = u(1.5, depth), s = u(s0, s1);
    furniture_.addClutter(road.point(s, sg * (edge + back)), road.headingAt(s0));
  }
  building(road, side, s0 + 1, s1 - 1, depth + u(1, 4));
}

}  // namespace pcl_smac::sim::detail
