// The facade relief of the scene generator: building triangles added to the street facades,
// from their own draws, so that the scene without it is the same scene with fewer triangles.
#include <algorithm>
#include <iterator>
#include <vector>

#include <gtest/gtest.h>

#include "pcl_smac/sim/scene.h"
#include "support/mesh_triangles.h"

namespace pcl_smac::sim {
namespace {

using pcl_smac_test::sortedTriangles;
using pcl_smac_test::TriangleKey;

TEST(SceneFacadeRelief, AddsBuildingTrianglesAndLeavesTheRestOfTheSceneAsItIs) {
  SceneParams with, without;
  without.facade_relief = false;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const Scene a = generateScene(with, seed), b = generateScene(without, seed);
    EXPECT_EQ(a.thing_count, b.thing_count) << seed;
    EXPECT_EQ(a.moving.size(), b.moving.size()) << seed;
    ASSERT_EQ(a.roads.size(), b.roads.size()) << seed;
    const auto ta = sortedTriangles(a.static_mesh), tb = sortedTriangles(b.static_mesh);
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
