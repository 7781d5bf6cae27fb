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

TEST(LaserRuns, LostReturnRunsCountGapsOnOneSurfaceOnly) {
  // Two sweeps of 1000 firings at 10 m; laser 0 loses firings 100-104 (a run of 5) and 300
  // (a run of 1); laser 1 loses 500-502, but its returns on either side lie at 10 and 14 m
  // (an object's edge, not a lost return).
  const Cloud full = sweeps(2, 1000);
  Cloud c;
  for (std::size_t i = 0; i < full.size(); ++i) {
    const std::size_t k = i % 1000;
    if (i < 1000 && ((k >= 100 && k < 105) || k == 300)) continue;
    if (i >= 1000 && k >= 500 && k < 503) continue;
    pcl::PointXYZI p = full[i];
    if (i >= 1000 && k >= 503 && k < 600) p.getVector3fMap() *= 1.4f;
    c.push_back(p);
  }
  const LostReturnRuns runs = lostReturnRuns(c, 1000);
  EXPECT_EQ(runs.runs, 2u);
  EXPECT_EQ(runs.lost, 6u);
  EXPECT_DOUBLE_EQ(runs.meanLength(), 3.0);
  EXPECT_NEAR(static_cast<double>(runs.firings), 2000.0, 4.0);  // every firing but the two sweeps' first
  LostReturnRuns twice = runs;
  twice += runs;
  EXPECT_EQ(twice.lost, 12u);
  EXPECT_DOUBLE_EQ(twice.meanLength(), 3.0);
  EXPECT_EQ(lostReturnRuns(sweeps(2, 1000), 1000).runs, 0u);
}
