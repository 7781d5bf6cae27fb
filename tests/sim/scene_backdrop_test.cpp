// The backdrop of the scene generator: blocks and groves behind the frontage, added last and
// from their own draws.
#include <algorithm>
#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "pcl_smac/sim/scene.h"

namespace pcl_smac::sim {
namespace {

Eigen::Vector2f centroid(const TriangleMesh& m, std::size_t triangle) {
  Eigen::Vector2f c = Eigen::Vector2f::Zero();
  for (int k = 0; k < 3; ++k) {
    const std::uint32_t v = m.indices()[3 * triangle + static_cast<std::size_t>(k)];
    c += Eigen::Vector2f(m.vertices()[3 * v], m.vertices()[3 * v + 1]);
  }
  return c / 3.0f;
}

TEST(SceneBackdrop, AddsBuildingsAndTreesBehindTheFrontageAndLeavesTheRestAsItIs) {
  SceneParams with, without;
  without.backdrop = false;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Scene a = generateScene(with, seed), b = generateScene(without, seed);
    const TriangleMesh &ma = a.static_mesh, &mb = b.static_mesh;
    ASSERT_GT(ma.triangleCount(), mb.triangleCount() + 1000) << seed;
    // The scene without the backdrop is the start of the scene with it, byte for byte.
    ASSERT_GE(ma.vertices().size(), mb.vertices().size());
    EXPECT_EQ(0, std::memcmp(ma.vertices().data(), mb.vertices().data(), mb.vertices().size() * sizeof(float))) << seed;
    EXPECT_TRUE(std::equal(mb.indices().begin(), mb.indices().end(), ma.indices().begin())) << seed;
    EXPECT_EQ(a.thing_count, b.thing_count);
    EXPECT_EQ(a.moving.size(), b.moving.size());
    std::size_t building = 0, vegetation = 0;
    for (std::size_t t = mb.triangleCount(); t < ma.triangleCount(); ++t) {
      const std::uint16_t semantic = ma.tagOfTriangle(static_cast<std::uint32_t>(t)).semantic;
      ASSERT_TRUE(semantic == 50 || semantic == 70 || semantic == 71) << semantic;
      (semantic == 50 ? building : vegetation) += 1;
      // Off every street, and at least 20 m beyond the corridor of one of them.
      const Eigen::Vector2f q = centroid(ma, t);
      bool far_behind_one = false;
      for (const Road& road : a.roads) {
        ASSERT_FALSE(road.covers(q, road.corridorOffset(0), road.corridorOffset(1), 0.0f)) << q.transpose();
        far_behind_one |= !road.covers(q, road.corridorOffset(0) + 20.0f, road.corridorOffset(1) + 20.0f, 0.0f);
      }
      EXPECT_TRUE(far_behind_one) << q.transpose();
    }
    EXPECT_GT(building, 0u) << seed;
    EXPECT_GT(vegetation, 0u) << seed;
  }
}

}  // namespace
}  // namespace pcl_smac::sim
