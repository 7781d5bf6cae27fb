// Grass height scatter: returns from terrain come back from below its surface, by per-ray
// draws, so the scan without it is the same scan with those points nearer; off by default.
#include <gtest/gtest.h>

#include "pcl_smac/core/class_config.h"
#include "pcl_smac/sim/simulator.h"
#include "ray_scatter_support.h"
#include "test_support.h"

namespace pcl_smac::sim {
namespace {

TEST(GrassHeightScatter, TerrainReturnsComeFromBelowTheSurfaceAndNothingElseMoves) {
  EXPECT_EQ(SceneParams().grass_height_scatter, 0.0);
  SimulatorParams with, without;
  with.scene.grass_height_scatter = 0.05;
  std::size_t terrain = 0, moved = 0;
  double drop = 0.0;
  expectOnlyClassMovesOutward(with, without, 72, [&](const Eigen::Vector3f& p, const Eigen::Vector3f& q) {
    moved += p.norm() > q.norm() + 1e-3f;
    // Near the sensor, on gently sloping ground, the drop below the surface is the depth.
    if (q.head<2>().norm() < 12.0f) drop += q.z() - p.z();
    terrain += q.head<2>().norm() < 12.0f;
  });
  ASSERT_GT(terrain, 500u);
  EXPECT_GT(moved, terrain / 2);
  EXPECT_NEAR(drop / static_cast<double>(terrain), 0.05, 0.02);
}

TEST(GrassHeightScatter, OutOfRangeIsRefused) {
  SceneParams p;
  p.grass_height_scatter = 0.3;
  EXPECT_NE(pcl_smac_test::errorOf([&] { generateScene(p, 1); }).find("grass_height_scatter"), std::string::npos);
}

}  // namespace
}  // namespace pcl_smac::sim
