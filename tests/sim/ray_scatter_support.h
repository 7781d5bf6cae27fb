#pragma once
// For the per-ray scatter knobs (foliage depth, grass height): the scans of seeds 3 and 4 with
// and without a knob return the same rays from the same surfaces, every point of another class
// is where it was, and each point of `semantic` lies along the same ray, no nearer; `visit`
// sees each such pair (with the knob, without it).
#include <cstdint>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "pcl_smac/core/class_config.h"
#include "pcl_smac/sim/simulator.h"

namespace pcl_smac::sim {

template <class Visit>
void expectOnlyClassMovesOutward(const SimulatorParams& with, const SimulatorParams& without, std::uint16_t semantic,
                                 Visit visit) {
  for (std::uint64_t seed = 3; seed <= 4; ++seed) {
    const SimulatedScan a = Simulator(with).scan(seed), b = Simulator(without).scan(seed);
    ASSERT_EQ(a.labels, b.labels) << seed;  // the same rays return, from the same surfaces
    ASSERT_EQ(a.cloud.size(), b.cloud.size()) << seed;
    for (std::size_t i = 0; i < a.cloud.size(); ++i) {
      const Eigen::Vector3f p = a.cloud[i].getVector3fMap(), q = b.cloud[i].getVector3fMap();
      if (semanticOf(a.labels[i]) != semantic) {
        ASSERT_EQ(p, q) << seed << " point " << i;
        continue;
      }
      // Along the same ray, farther out.
      EXPECT_NEAR(p.normalized().dot(q.normalized()), 1.0f, 1e-5f);
      EXPECT_GE(p.norm(), q.norm() - 1e-4f);
      visit(p, q);
    }
  }
}

}  // namespace pcl_smac::sim
