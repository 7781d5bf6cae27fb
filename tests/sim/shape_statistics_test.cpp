// ClassShapeStatistics on clouds whose shapes are known: a flat road and a vertical wall.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "pcl_smac/core/error.h"
#include "pcl_smac/core/class_config.h"
#include "pcl_smac/sim/shape_statistics.h"
#include "test_support.h"

namespace pcl_smac::sim {
namespace {

using pcl_smac_test::polarPoint;

// Road (40) on the ground plane below the horizon out to 40 m, and a cylindrical facade
// (building, 50) of radius 12 m from the ground to 6 m: one point per pixel centre of the
// HDL-64E image.
void roadAndFacade(const SensorParams& s, Cloud& cloud, std::vector<std::uint32_t>& labels) {
  for (int r = 0; r < s.height; ++r)
    for (int c = 0; c < s.width; ++c) {
      const double el = s.fov_up_deg - (r + 0.5) * (s.fov_up_deg - s.fov_down_deg) / s.height;
      const double az = -((c + 0.5) / s.width * 2.0 - 1.0) * 180.0;
      const double t = std::tan(el * M_PI / 180.0);
      const double ground = t < 0.0 ? -s.mount_height / t : 1e9;  // horizontal distance to the ground
      if (ground < 12.0) {
        cloud.push_back(polarPoint(ground / std::cos(el * M_PI / 180.0), az, el));
        labels.push_back(encodePanoptic(40, 0));
      } else if (12.0 * t + s.mount_height < 6.0) {
        cloud.push_back(polarPoint(12.0 / std::cos(el * M_PI / 180.0), az, el));
        labels.push_back(encodePanoptic(50, 0));
      }
    }
}

TEST(ClassShapeStatistics, RoadIsFlatAndLowAndAFacadeIsVertical) {
  const SensorParams s = SensorParams::hdl64();
  const ClassConfig config = ClassConfig::loadDefault();
  Cloud cloud;
  std::vector<std::uint32_t> labels;
  roadAndFacade(s, cloud, labels);
  ClassShapeStatistics stats(s);
  stats.add(cloud, labels, config);
  stats.add(cloud, {}, config);  // unlabelled: nothing
  const auto& road = stats.classes().at(config.toTrain(40));
  const auto& wall = stats.classes().at(config.toTrain(50));
  const double h0 = stats.options().height_min;
  EXPECT_NEAR(*histogramQuantile(road.height, 0.5, h0), 0.0, 1e-9);  // the bin centred on the ground
  EXPECT_GT(*histogramQuantile(road.verticality, 0.1), 0.95);
  EXPECT_LT(*histogramQuantile(road.roughness, 0.9), 0.005);
  EXPECT_LT(*histogramQuantile(wall.verticality, 0.9), 0.05);
  EXPECT_LT(*histogramQuantile(wall.roughness, 0.9), 0.005);
  const double wall_median = *histogramQuantile(wall.height, 0.5, h0);
  EXPECT_GT(wall_median, 0.5);  // the beams see the facade from the ground to 2.4 m
  EXPECT_LT(wall_median, 2.0);
  EXPECT_EQ(road.height.total() + wall.height.total(), cloud.size());
  // The facade stands 12 m away (the 10-12.5 m bin); the road runs from the car out to it.
  EXPECT_NEAR(*histogramQuantile(wall.distance, 0.1), 11.25, 1e-9);
  EXPECT_NEAR(*histogramQuantile(wall.distance, 0.9), 11.25, 1e-9);
  EXPECT_LT(*histogramQuantile(road.distance, 0.1), 5.0);
  EXPECT_EQ(road.distance.total(), road.height.total());
  // The same cloud twice has the same shape: TV distance 0; a road against a wall: far apart.
  ClassShapeStatistics again(s);
  again.add(cloud, labels, config);
  EXPECT_DOUBLE_EQ(*totalVariation(road.verticality, again.classes().at(config.toTrain(40)).verticality), 0.0);
  EXPECT_GT(*totalVariation(road.verticality, wall.verticality), 0.9);
  // Along a row (a laser) both stay at one range: second differences 0, in the first bin.
  EXPECT_NEAR(*histogramQuantile(wall.along_laser, 0.9), stats.options().along_laser_bin / 2, 1e-12);
  EXPECT_NEAR(*histogramQuantile(road.along_laser, 0.9), stats.options().along_laser_bin / 2, 1e-12);
  labels.pop_back();
  EXPECT_THROW(stats.add(cloud, labels, config), Error);
  EXPECT_FALSE(histogramQuantile(Histogram(0.1, 10), 0.5));
}

TEST(ClassShapeStatistics, AlongLaserSecondDifferencesMeasureRangeNoise) {
  // The facade of the test above with Gaussian range noise of std 1 cm: the median second
  // difference along a laser is 1.65 x 1 cm; points beyond the range limit do not count.
  const SensorParams s = SensorParams::hdl64();
  const ClassConfig config = ClassConfig::loadDefault();
  Cloud cloud;
  std::vector<std::uint32_t> labels;
  roadAndFacade(s, cloud, labels);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (auto& p : cloud.points) {
    const double r = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z), k = (r + noise(rng)) / r;
    p.x = static_cast<float>(p.x * k), p.y = static_cast<float>(p.y * k), p.z = static_cast<float>(p.z * k);
  }
  ClassShapeStatistics stats(s);
  stats.add(cloud, labels, config);
  const auto& wall = stats.classes().at(config.toTrain(50)).along_laser;
  ASSERT_GT(wall.total(), 10000u);
  EXPECT_NEAR(*histogramQuantile(wall, 0.5), 0.0165, 0.002);
  ShapeStatisticsOptions near;
  near.along_laser_max_range = 10.0;  // the facade is 12 m away
  ClassShapeStatistics close(s, near);
  close.add(cloud, labels, config);
  EXPECT_EQ(close.classes().at(config.toTrain(50)).along_laser.total(), 0u);
  EXPECT_GT(close.classes().at(config.toTrain(40)).along_laser.total(), 0u);
  near.along_laser_bin = 0.0;
  EXPECT_THROW(ClassShapeStatistics(s, near), Error);
}

}  // namespace
}  // namespace pcl_smac::sim
