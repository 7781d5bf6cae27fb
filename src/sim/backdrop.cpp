#include "backdrop.h"

#include <algorithm>
#include <cmath>

#include "pcl_smac/sim/random.h"

namespace pcl_smac::sim {
namespace {

using V2 = Eigen::Vector2f;
using V3 = Eigen::Vector3f;

constexpr std::uint16_t kBuilding = 50, kVegetation = 70, kTrunk = 71;  // SemanticKITTI raw ids

float u(Rng& rng, double a, double b) { return static_cast<float>(rng.uniform(a, b)); }

std::uint32_t surface(TriangleMesh& mesh, std::uint16_t semantic, float albedo, float no_return = 0.0f,
                      float transmission = 0.0f, float depth_scatter = 0.0f, float speckle = 0.15f) {
  SurfaceTag t;
  t.semantic = semantic;
  t.albedo = albedo;
  t.no_return = no_return;
  t.transmission = transmission;
  t.depth_scatter = depth_scatter;
  t.speckle = speckle;
  return mesh.addTag(t);
}

// A block: one volume, or two of different heights (a stepped roof line).
void block(const Road& road, int side, float s, float lateral, float width, const BackdropSite& site, Rng& rng,
           TriangleMesh& mesh) {
  const float sg = side == 0 ? -1.0f : 1.0f;
  const float depth = u(rng, 8, 16);
  const V2 c = road.point(s, sg * (lateral + depth / 2));
  const float yaw = road.headingAt(s) + u(rng, -0.15, 0.15);
  if (!site.claim(c, V2(width / 2, depth / 2), yaw)) return;
  const Eigen::Affine3f pose = poseXYZYaw(c.x(), c.y(), site.ground(c) - 0.5f, yaw);
  const std::uint32_t wall = surface(mesh, kBuilding, u(rng, 0.4, 0.62), 0.0f, 0.0f, 0.0f, site.wall_speckle);
  const float storey = u(rng, 2.8, 3.3);
  const auto height = [&]() { return 0.5f + storey * static_cast<float>(rng.normalClamped(3.0, 1.2, 2, 6)); };
  if (width > 12.0f && rng.chance(0.5)) {
    const float cut = u(rng, 0.3, 0.7) * width;
    mesh.addBox(pose, V3(-width / 2, -depth / 2, 0), V3(-width / 2 + cut, depth / 2, height()), wall);
    mesh.addBox(pose, V3(-width / 2 + cut, -depth / 2, 0), V3(width / 2, depth / 2, height()), wall);
  } else {
    mesh.addBox(pose, V3(-width / 2, -depth / 2, 0), V3(width / 2, depth / 2, height()), wall);
  }
}

// A grove: tall trees side by side, their crowns touching (a park's edge, old trees).
void grove(const Road& road, int side, float s, float lateral, float width, const BackdropSite& site, Rng& rng,
           TriangleMesh& mesh) {
  const float sg = side == 0 ? -1.0f : 1.0f;
  const std::uint32_t leaves = surface(mesh, kVegetation, u(rng, 0.33, 0.48), 0.03f, 0.1f, site.foliage_depth_scatter,
                                          site.foliage_speckle);
  const std::uint32_t bark = surface(mesh, kTrunk, u(rng, 0.3, 0.42), 0.0f, 0.0f, 0.0f, site.bark_speckle);
  for (float t = s - width / 2; t < s + width / 2;) {
    const float r = u(rng, 2.5, 5.0);
    const V2 c = road.point(t + r, sg * (lateral + u(rng, 0, 12)));
    if (site.claim(c, V2(r, r), 0.0f)) {
      const float base = u(rng, 1.5, 4.0), h = u(rng, 6, 14);
      const Eigen::Affine3f pose = poseXYZYaw(c.x(), c.y(), site.ground(c), u(rng, 0, 6.28));
      mesh.addBar(pose, V3(0, 0, -0.2f), V3(0, 0, base + h * 0.4f), u(rng, 0.15, 0.35), 6, bark);
      mesh.addBlob(pose, V3(0, 0, base + h / 2), V3(r * 1.1f, r, h / 2), 5, 9, 0.4f, rng, leaves);
    }
    t += 2.0f * r * u(rng, 0.7, 1.0);
  }
}

}  // namespace

void addBackdrop(const Road& road, const BackdropSite& site, Rng& rng, TriangleMesh& mesh) {
  for (int side = 0; side < 2; ++side)
    for (float s = road.s_begin; s < road.s_end - 6.0f;) {
      const float width = std::min(u(rng, 8, 24), road.s_end - s);
      const float lateral = road.corridorOffset(side) + u(rng, site.near, site.far);
      if (rng.chance(site.vegetation_share))
        grove(road, side, s + width / 2, lateral, width, site, rng, mesh);
      else
        block(road, side, s + width / 2, lateral, width, site, rng, mesh);
      s += width + u(rng, 0.5, 4);
    }
}

}  // namespace pcl_smac::sim
