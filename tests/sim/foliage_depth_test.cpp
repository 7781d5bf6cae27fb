// Foliage depth scatter: returns from vegetation come back from behind its surface, by per-ray
// draws, so the scan without it is the same scan with those points nearer.
#include <cmath>

#include <gtest/gtest.h>

#include "pcl_smac/core/class_config.h"
#include "pcl_smac/sim/simulator.h"
#include "test_support.h"

namespace pcl_smac::sim {
namespace {

TEST(FoliageDepthScatter, VegetationReturnsComeFromBehindTheSurfaceAndNothingElseMoves) {
  SimulatorParams with, without;
  without.scene.foliage_depth_scatter = 0.0;
  std::size_t vegetation = 0;
  double deeper = 0.0;
  for (std::uint64_t seed = 3; seed <= 4; ++seed) {
    const SimulatedScan a = Simulator(with).scan(seed), b = Simulator(without).scan(seed);
    ASSERT_EQ(a.labels, b.labels) << seed;  // the same rays return, from the same surfaces
    ASSERT_EQ(a.cloud.size(), b.cloud.size()) << seed;
    for (std::size_t i = 0; i < a.cloud.size(); ++i) {
      const Eigen::Vector3f p = a.cloud[i].getVector3fMap(), q = b.cloud[i].getVector3fMap();
      if (semanticOf(a.labels[i]) != 70) {
        ASSERT_EQ(p, q) << seed << " point " << i;
        continue;
      }
      // Along the same ray, farther out.
      EXPECT_NEAR(p.normalized().dot(q.normalized()), 1.0f, 1e-5f);
      EXPECT_GE(p.norm(), q.norm() - 1e-4f);
      deeper += p.norm() - q.norm();
      ++vegetation;
    }
  }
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
