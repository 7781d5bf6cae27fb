// The facade relief of the scene generator: building triangles added to the street facades,
// from their own draws, so that the scene without it is the same scene with fewer triangles.
#include <algorithm>
#include <array>
#include <vector>

#include <gtest/gtest.h>

#include "pcl_smac/sim/scene.h"

namespace pcl_smac::sim {
namespace {

/// A triangle as its nine coordinates and its semantic tag, comparable.
using TriangleKey = std::array<float, 10>;

std::vector<TriangleKey> trianglesOf(const TriangleMesh& m) {
  std::vector<TriangleKey> out(m.triangleCount());
  for (std::size_t t = 0; t < out.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = m.indices()[3 * t + static_cast<std::size_t>(k)];
      for (int d = 0; d < 3; ++d) out[t][static_cast<std::size_t>(3 * k + d)] = m.vertices()[3 * v + d];
    }
    out[t][9] = m.tagOfTriangle(static_cast<std::uint32_t>(t)).semantic;
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(SceneFacadeRelief, AddsBuildingTrianglesAndLeavesTheRestOfTheSceneAsItIs) {
  SceneParams with, without;
  without.facade_relief = false;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const Scene a = generateScene(with, seed), b = generateScene(without, seed);
    EXPECT_EQ(a.thing_count, b.thing_count) << seed;
    EXPECT_EQ(a.moving.size(), b.moving.size()) << seed;
    ASSERT_EQ(a.roads.size(), b.roads.size()) << seed;
    const auto ta = trianglesOf(a.static_mesh), tb = trianglesOf(b.static_mesh);
    ASSERT_GT(ta.size(), tb.size() + 100) << seed;
    // Every triangle of the plain scene is in the one with relief...
    EXPECT_TRUE(std::includes(ta.begin(), ta.end(), tb.begin(), tb.end())) << seed;
    // ...and every added one is a building's.
    std::vector<TriangleKey> added;
    std::set_difference(ta.begin(), ta.end(), tb.begin(), tb.end(), std::back_inserter(added));
    EXPECT_EQ(added.size(), ta.size() - tb.size()) << seed;
    for (const TriangleKey& k : added) ASSERT_EQ(k[9], 50.0f) << seed;
  }
}

}  // namespace
}  // namespace pcl_smac::sim
