// Foliage depth scatter: returns from vegetation come back from behind its surface, by per-ray
// draws, so the scan without it is the same scan with those points nearer.
#include <cmath>

#include <gtest/gtest.h>

#include "pcl_smac/core/class_config.h"
#include "pcl_smac/sim/simulator.h"
#include "ray_scatter_support.h"
#include "test_support.h"

namespace pcl_smac::sim {
namespace {

TEST(FoliageDepthScatter, VegetationReturnsComeFromBehindTheSurfaceAndNothingElseMoves) {
  SimulatorParams with, without;
  without.scene.foliage_depth_scatter = 0.0;
  std::size_t vegetation = 0;
  double deeper = 0.0;
  expectOnlyClassMovesOutward(with, without, 70, [&](const Eigen::Vector3f& p, const Eigen::Vector3f& q) {
    deeper += p.norm() - q.norm();
    ++vegetation;
  });
  ASSERT_GT(vegetation, 1000u);
  // Exponential depths with the default mean.
  EXPECT_NEAR(deeper / static_cast<double>(vegetation), SceneParams().foliage_depth_scatter, 0.02);
}

TEST(FoliageDepthScatter, OutOfRangeIsRefused) {
  SceneParams p;
  p.foliage_depth_scatter = -0.1;
  EXPECT_NE(pcl_smac_test::errorOf([&] { generateScene(p, 1); }).find("foliage_depth_scatter"), std::string::npos);
}

}  // namespace
}  // namespace pcl_smac::sim
