// Marked and unmarked parking strips: an unmarked strip is the same surface labelled road, drawn
// from its own stream, so the share changes the labels of the strips and nothing else.
#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

#include "pcl_smac/sim/scene.h"
#include "support/mesh_triangles.h"
#include "test_support.h"

namespace pcl_smac::sim {
namespace {

constexpr float kRoad = 40.0f, kParking = 44.0f, kLaneMarking = 60.0f;

/// The scene's triangles, sorted, without lane markings (an unmarked strip has no edge line)
/// and with parking written as road.
std::vector<pcl_smac_test::TriangleKey> asUnmarked(const TriangleMesh& m) {
  std::vector<pcl_smac_test::TriangleKey> out;
  for (pcl_smac_test::TriangleKey k : pcl_smac_test::sortedTriangles(m)) {
    if (k[9] == kLaneMarking) continue;
    if (k[9] == kParking) k[9] = kRoad;
    out.push_back(k);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::size_t parkingTriangles(const TriangleMesh& m) {
  std::size_t n = 0;
  for (std::size_t t = 0; t < m.triangleCount(); ++t)
    n += m.tagOfTriangle(static_cast<std::uint32_t>(t)).semantic == static_cast<std::uint32_t>(kParking);
  return n;
}

TEST(SceneParkingMarks, UnmarkedStripsAreTheSameSurfaceLabelledRoad) {
  SceneParams all, none, share;
  all.marked_parking_share = 1.0;
  none.marked_parking_share = 0.0;
  std::size_t marked_total = 0, default_total = 0;
  for (std::uint64_t seed = 1; seed <= 24; ++seed) {
    const Scene a = generateScene(all, seed), b = generateScene(none, seed), c = generateScene(share, seed);
    EXPECT_EQ(a.thing_count, b.thing_count) << seed;
    EXPECT_EQ(a.moving.size(), b.moving.size()) << seed;
    EXPECT_EQ(parkingTriangles(b.static_mesh), 0u) << seed;
    EXPECT_EQ(asUnmarked(a.static_mesh), asUnmarked(b.static_mesh)) << seed;
    EXPECT_EQ(asUnmarked(a.static_mesh), asUnmarked(c.static_mesh)) << seed;
    marked_total += parkingTriangles(a.static_mesh);
    default_total += parkingTriangles(c.static_mesh);
  }
  // Some of the scenes have strips; the default marks some of them, not all.
  EXPECT_GT(marked_total, 0u);
  EXPECT_GT(default_total, 0u);
  EXPECT_LT(default_total, marked_total);
}

TEST(SceneParkingMarks, ShareOutsideZeroToOneIsRefused) {
  SceneParams p;
  p.marked_parking_share = 1.5;
  EXPECT_NE(pcl_smac_test::errorOf([&] { generateScene(p, 1); }).find("marked_parking_share"), std::string::npos);
}

}  // namespace
}  // namespace pcl_smac::sim
