#include <cmath>

#include <gtest/gtest.h>

#include "pcl_smac/core/range/laser_runs.h"

using namespace pcl_smac;

namespace {

// `lasers` sweeps of `points` points each in laser order, each from azimuth 0 up through
// +pi, then from -pi back up to 0, as KITTI stores them.
Cloud sweeps(int lasers, int points) {
  Cloud c;
  for (int l = 0; l < lasers; ++l)
    for (int i = 0; i < points; ++i) {
      const double yaw = std::remainder((i + 0.5) * 2.0 * M_PI / points, 2.0 * M_PI);
      c.push_back(pcl::PointXYZI(static_cast<float>(10 * std::cos(yaw)), static_cast<float>(10 * std::sin(yaw)),
                                 static_cast<float>(-l * 0.1), 0.1f));
    }
  return c;
}

}  // namespace

TEST(LaserRuns, OneRunPerSweep) {
  const auto runs = splitLaserRuns(sweeps(4, 500));
  ASSERT_EQ(runs.size(), 4u);
  for (int l = 0; l < 4; ++l) {
    EXPECT_EQ(runs[l].begin, 500u * l);
    EXPECT_EQ(runs[l].size(), 500u);
  }
  EXPECT_TRUE(splitLaserRuns(Cloud()).empty());
}

TEST(LaserRuns, SeamSliversJoinTheLaserBeforeThem) {
  // A deskewed scan: after laser 0 ends just below azimuth 0, two points jitter across the
  // forward direction (just above 0, then just below) before laser 1 starts above 0.
  Cloud c = sweeps(1, 300);
  const Cloud next = sweeps(1, 300);
  c.push_back(pcl::PointXYZI(10.0f, 0.001f, 0.0f, 0.1f));   // yaw just above 0
  c.push_back(pcl::PointXYZI(10.0f, -0.001f, 0.0f, 0.1f));  // yaw just below 0
  c += next;
  const auto runs = splitLaserRuns(c);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].size(), 302u);
  EXPECT_EQ(runs[1].begin, 302u);
  // Without merging, the sliver is a run of its own.
  EXPECT_EQ(splitLaserRuns(c, 1).size(), 3u);
}
