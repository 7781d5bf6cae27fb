// Cambered streets and lower curbs: each street's lanes fall from a crown to their edges, the
// things on the lanes stand on it, and the camber is drawn from its own stream, so buildings,
// vegetation and every other draw stay where they were.
#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

#include "pcl_smac/sim/road.h"
#include "pcl_smac/sim/scene.h"
#include "support/mesh_triangles.h"
#include "test_support.h"

namespace pcl_smac::sim {
namespace {

constexpr float kRoad = 40.0f;
constexpr float kBuilding = 50.0f, kVegetation = 70.0f, kPole = 80.0f;

std::vector<pcl_smac_test::TriangleKey> ofClasses(const TriangleMesh& m, std::initializer_list<float> classes) {
  std::vector<pcl_smac_test::TriangleKey> out;
  for (const auto& k : pcl_smac_test::sortedTriangles(m))
    if (std::find(classes.begin(), classes.end(), k[9]) != classes.end()) out.push_back(k);
  return out;
}

float highestRoadVertex(const TriangleMesh& m) {
  float z = -1e9f;
  for (const auto& k : pcl_smac_test::sortedTriangles(m))
    if (k[9] == kRoad) z = std::max({z, k[2], k[5], k[8]});
  return z;
}

TEST(SceneCamber, RoadSurfaceFallsFromTheCrownToTheLaneEdges) {
  Road road;
  road.lane_width = 3.0f;
  road.lanes_per_direction = 1;
  road.parking_width[0] = 2.0f;
  road.crown = 0.06f;
  EXPECT_FLOAT_EQ(road.surfaceZ(0.0f), 0.06f);
  EXPECT_FLOAT_EQ(road.surfaceZ(1.5f), 0.03f);
  EXPECT_FLOAT_EQ(road.surfaceZ(-1.5f), 0.03f);
  EXPECT_FLOAT_EQ(road.surfaceZ(3.0f), 0.0f);
  EXPECT_FLOAT_EQ(road.surfaceZ(-4.0f), 0.0f);  // the parking strip is the gutter's height
  road.crown = 0.0f;
  EXPECT_FLOAT_EQ(road.surfaceZ(0.0f), 0.0f);
}

TEST(SceneCamber, StreetsAreCamberedAndTheRestOfTheSceneStays) {
  SceneParams flat, cambered;
  flat.road_crossfall = 0.0;
  int with_crown = 0;
  for (std::uint64_t seed = 1; seed <= 16; ++seed) {
    const Scene a = generateScene(flat, seed), b = generateScene(cambered, seed);
    ASSERT_EQ(a.roads.size(), b.roads.size()) << seed;
    EXPECT_EQ(a.thing_count, b.thing_count) << seed;
    EXPECT_EQ(ofClasses(a.static_mesh, {kBuilding, kVegetation, kPole}),
              ofClasses(b.static_mesh, {kBuilding, kVegetation, kPole})) << seed;
    float crown = 0.0f;
    for (std::size_t r = 0; r < b.roads.size(); ++r) {
      EXPECT_EQ(a.roads[r].crown, 0.0f);
      EXPECT_GE(b.roads[r].crown, 0.3f * 0.025f * b.roads[r].lanesHalfWidth() - 1e-6f);
      EXPECT_LE(b.roads[r].crown, 0.12f);
      EXPECT_GE(b.roads[r].curb_height, 0.06f);
      EXPECT_LE(b.roads[r].curb_height, 0.16f);
      crown = std::max(crown, b.roads[r].crown);
    }
    with_crown += crown > 0.0f;
    // The flat streets are level (each street a millimetre above the one before); the
    // cambered ones rise to their crown.
    EXPECT_LT(highestRoadVertex(a.static_mesh), 0.001f * static_cast<float>(a.roads.size()) + 1e-4f) << seed;
    EXPECT_NEAR(highestRoadVertex(b.static_mesh), crown, 0.001f * static_cast<float>(b.roads.size()) + 1e-4f) << seed;
    // The ego drives on its lane's surface.
    EXPECT_NEAR(b.egoPoseAt(0.0).translation().z(), b.roads[0].surfaceZ(b.ego_lateral), 1e-6f) << seed;
    EXPECT_GT(b.egoPoseAt(0.0).translation().z(), 0.0f) << seed;
  }
  EXPECT_EQ(with_crown, 16);
}

TEST(SceneCamber, KnobsOutOfRangeAreRefused) {
  SceneParams p;
  p.road_crossfall = 0.2;
  EXPECT_NE(pcl_smac_test::errorOf([&] { generateScene(p, 1); }).find("road_crossfall"), std::string::npos);
  SceneParams q;
  q.curb_height_min = 0.3;
  EXPECT_NE(pcl_smac_test::errorOf([&] { generateScene(q, 1); }).find("curb_height_min"), std::string::npos);
}

}  // namespace
}  // namespace pcl_smac::sim
