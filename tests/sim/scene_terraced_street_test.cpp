// Terraced streets: the ego's street lined on both sides by facades at the back of narrow
// sidewalks. The choice comes from its own stream, so a scene that is not terraced is the scene
// the generator makes without them.
#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "pcl_smac/sim/scene.h"
#include "support/mesh_triangles.h"
#include "test_support.h"

namespace pcl_smac::sim {
namespace {

using pcl_smac_test::sortedTriangles;

constexpr std::uint32_t kBuilding = 50;

/// Share of 2 m stretches of the ego's street within 40 m of the ego, both sides, covered by a
/// building triangle that lies within 0.6 m behind the sidewalk's outer edge (a facade there).
double facadeCover(const Scene& scene) {
  const Road& road = scene.roads.front();
  const TriangleMesh& m = scene.static_mesh;
  std::set<std::pair<int, int>> covered;
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    if (m.tagOfTriangle(static_cast<std::uint32_t>(t)).semantic != kBuilding) continue;
    float s_min = 1e9f, s_max = -1e9f;
    int sides = 0;
    bool in_band = true;
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t v = m.indices()[3 * t + static_cast<std::size_t>(c)];
      const Eigen::Vector2f sl = road.project(Eigen::Vector2f(m.vertices()[3 * v], m.vertices()[3 * v + 1]));
      const int side = sl.y() < 0 ? 0 : 1;
      const float behind = std::abs(sl.y()) - road.corridorOffset(side);
      in_band = in_band && behind >= -0.01f && behind < 0.6f;
      sides |= 1 << side;
      s_min = std::min(s_min, sl.x());
      s_max = std::max(s_max, sl.x());
    }
    if (!in_band || sides == 3) continue;
    const int side = sides == 1 ? 0 : 1;
    for (int k = static_cast<int>(std::floor(std::max(s_min, -40.0f) / 2.0f)); k < std::ceil(std::min(s_max, 40.0f) / 2.0f); ++k)
      covered.insert({side, k});
  }
  return static_cast<double>(covered.size()) / 80.0;
}

TEST(SceneTerracedStreet, EachSceneIsEitherTheTerracedOneOrTheOneWithout) {
  SceneParams never, always, share;
  never.terraced_street_share = 0.0;
  always.terraced_street_share = 1.0;
  int terraced = 0, plain = 0;
  double cover_terraced = 0.0, cover_plain = 0.0;
  for (std::uint64_t seed = 1; seed <= 16; ++seed) {
    const Scene a = generateScene(never, seed), b = generateScene(always, seed), c = generateScene(share, seed);
    const auto ta = sortedTriangles(a.static_mesh), tb = sortedTriangles(b.static_mesh), tc = sortedTriangles(c.static_mesh);
    EXPECT_NE(ta, tb) << seed;
    const bool is_plain = tc == ta, is_terraced = tc == tb;
    EXPECT_TRUE(is_plain || is_terraced) << seed;
    plain += is_plain;
    terraced += is_terraced;
    for (int side = 0; side < 2; ++side) {
      EXPECT_GE(b.roads[0].sidewalk_width[side], 1.5f) << seed;
      EXPECT_LE(b.roads[0].sidewalk_width[side], 2.5f) << seed;
      EXPECT_EQ(b.roads[0].verge_width[side], 0.0f) << seed;
    }
    cover_terraced += facadeCover(b) / 16.0;
    cover_plain += facadeCover(a) / 16.0;
  }
  EXPECT_GT(terraced, 0);
  EXPECT_GT(plain, terraced);  // the default share is under a half
  // Facades line most of a terraced street; an ordinary one has gardens, gaps and green.
  EXPECT_GT(cover_terraced, 0.7);
  EXPECT_LT(cover_plain, cover_terraced - 0.3);
}

TEST(SceneTerracedStreet, ShareOutsideZeroToOneIsRefused) {
  SceneParams p;
  p.terraced_street_share = -0.1;
  EXPECT_NE(pcl_smac_test::errorOf([&] { generateScene(p, 1); }).find("terraced_street_share"), std::string::npos);
}

}  // namespace
}  // namespace pcl_smac::sim
