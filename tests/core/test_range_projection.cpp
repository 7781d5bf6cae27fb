#include <cmath>
#include <limits>
#include <set>

#include <gtest/gtest.h>

#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/core/range/range_projection.h"
#include "test_support.h"

using namespace pcl_smac;
using pcl_smac_test::polarPoint;

namespace {

// A 4 x 8 sensor, fov +10 / -30 deg: rows are 10 deg bands centred at +5, -5, -15, -25;
// column c holds azimuths around 157.5 - 45 c deg (+x lands at column W/2 = 4).
SensorParams tinySensor() {
  SensorParams s;
  s.name = "tiny";
  s.height = 4;
  s.width = 8;
  s.fov_up_deg = 10.0;
  s.fov_down_deg = -30.0;
  return s;
}

double azimuthOfColumn(int c) { return 157.5 - 45.0 * c; }
double elevationOfRow(int r) { return 5.0 - 10.0 * r; }

Cloud handMadeCloud() {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  Cloud c;
  c.push_back(polarPoint(10, azimuthOfColumn(3), elevationOfRow(0), 0.2f));  // 0
  c.push_back(polarPoint(5, azimuthOfColumn(4), elevationOfRow(1), 0.4f));   // 1 loses to 2
  c.push_back(polarPoint(3, azimuthOfColumn(4), elevationOfRow(1), 0.6f));   // 2
  c.push_back(polarPoint(20, azimuthOfColumn(7), elevationOfRow(3), 0.8f));  // 3
  pcl::PointXYZI bad;
  bad.x = nan, bad.y = 1, bad.z = 1, bad.intensity = 0;
  c.push_back(bad);                                                          // 4 NaN
  bad.x = bad.y = bad.z = 0;
  c.push_back(bad);                                                          // 5 origin
  c.push_back(polarPoint(8, azimuthOfColumn(0), 20.0, 0.1f));                // 6 above the fov
  bad.x = inf, bad.y = 0, bad.z = 0;
  c.push_back(bad);                                                          // 7 Inf
  return c;
}

}  // namespace

TEST(RangeProjection, HandMadeCloudGivesTheExpectedGrid) {
  const RangeImage img = RangeProjection(tinySensor()).project(handMadeCloud());
  // Expected winning point per pixel (-1 empty):
  //   row 0:  6 -1 -1  0 -1 -1 -1 -1
  //   row 1: -1 -1 -1 -1  2 -1 -1 -1
  //   row 2: -1 -1 -1 -1 -1 -1 -1 -1
  //   row 3: -1 -1 -1 -1 -1 -1 -1  3
  const std::vector<std::int32_t> expected = {
      6,  -1, -1, 0,  -1, -1, -1, -1,  //
      -1, -1, -1, -1, 2,  -1, -1, -1,  //
      -1, -1, -1, -1, -1, -1, -1, -1,  //
      -1, -1, -1, -1, -1, -1, -1, 3};
  EXPECT_EQ(img.pixel_point, expected);
  EXPECT_EQ(img.point_pixel, (std::vector<std::int32_t>{3, 12, 12, 31, -1, -1, 0, -1}));
  EXPECT_EQ(img.lost_points, std::vector<std::int32_t>{1});
  EXPECT_EQ(img.skipped_points, 3u);
  EXPECT_EQ(img.out_of_fov_points, 1u);
  EXPECT_FLOAT_EQ(img.range[12], 3.0f);
  EXPECT_FLOAT_EQ(img.remission[12], 0.6f);
  EXPECT_EQ(img.range[1], -1.0f);
}

TEST(RangeProjection, PlusXLandsAtTheCentreColumn) {
  Cloud c;
  c.push_back(polarPoint(10, 0.0, -5.0));
  c.push_back(polarPoint(10, 0.0, -15.0));
  const RangeImage img = RangeProjection(tinySensor()).project(c);
  EXPECT_EQ(img.point_pixel[0] % 8, 4);
  EXPECT_EQ(img.point_pixel[0] / 8, 1);
  EXPECT_EQ(img.point_pixel[1] / 8, 2);
}

TEST(RangeProjection, InputChannelsAreNormalisedAndMasked) {
  const RangeProjection proj(tinySensor());
  const RangeImage img = proj.project(handMadeCloud());
  const ChannelNormalization n;
  const float* px = &img.input[12 * RangeImage::kInputChannels];
  EXPECT_NEAR(px[0], (3.0f - n.mean[0]) / n.std[0], 1e-5);
  EXPECT_NEAR(px[1], (img.xyz[36] - n.mean[1]) / n.std[1], 1e-5);
  EXPECT_NEAR(px[3], (img.xyz[38] - n.mean[3]) / n.std[3], 1e-5);
  EXPECT_NEAR(px[4], (0.6f - n.mean[4]) / n.std[4], 1e-5);
  EXPECT_EQ(px[5], 1.0f);
  const float* empty = &img.input[1 * RangeImage::kInputChannels];
  for (int k = 0; k < RangeImage::kInputChannels; ++k) EXPECT_EQ(empty[k], 0.0f);
}

TEST(RangeProjection, IntensityScaleApplies) {
  SensorParams s = tinySensor();
  s.intensity_scale = 1.0 / 255.0;
  Cloud c;
  c.push_back(polarPoint(10, 0.0, -5.0, 255.0f));
  const RangeImage img = RangeProjection(s).project(c);
  EXPECT_NEAR(img.remission[img.point_pixel[0]], 1.0f, 1e-6);
}

namespace {

// The rows the points [from, to) of a projected cloud landed in.
std::set<int> rowsOf(const RangeImage& img, std::size_t from, std::size_t to) {
  std::set<int> rows;
  for (std::size_t i = from; i < to; ++i) rows.insert(img.point_pixel[i] / img.width);
  return rows;
}

}  // namespace

TEST(RangeProjection, LaserRowsKeepEachLaserInTheRowOfItsMedianElevation) {
  SensorParams s = tinySensor();
  // Four lasers at the rows' centres, each wandering +-7 deg over its sweep: across two rows.
  const Cloud cloud = pcl_smac_test::laserOrderCloud({5.0, -5.0, -15.0, -25.0}, 400, 7.0);
  const RangeImage by_elevation = RangeProjection(s).project(cloud);
  s.row_assignment = RowAssignment::kLaserMedian;
  const RangeProjection by_laser(s);
  const RangeImage image = by_laser.project(cloud);
  for (int l = 0; l < 4; ++l) {
    const std::size_t from = 400u * l, to = from + 400u;
    EXPECT_GT(rowsOf(by_elevation, from, to).size(), 1u) << l;
    EXPECT_EQ(rowsOf(image, from, to), std::set<int>{l}) << l;
  }
  for (std::size_t i = 0; i < cloud.size(); ++i)
    EXPECT_EQ(image.point_pixel[i] % image.width, by_elevation.point_pixel[i] % image.width) << i;  // columns kept
  // Turned about z, the cloud no longer splits into four runs where the azimuth passes 0: rows
  // by elevation; with the runs found before the turn, by laser again.
  Cloud turned = cloud;
  const float c = std::cos(1.0f), sn = std::sin(1.0f);
  for (auto& p : turned.points) {
    const float x = p.x, y = p.y;
    p.x = c * x - sn * y;
    p.y = sn * x + c * y;
  }
  EXPECT_EQ(by_laser.project(turned).point_pixel, RangeProjection(tinySensor()).project(turned).point_pixel);
  const RangeImage given = by_laser.project(turned, splitLaserRuns(cloud));
  for (int l = 0; l < 4; ++l) EXPECT_EQ(rowsOf(given, 400u * l, 400u * l + 400u), std::set<int>{l}) << l;
  EXPECT_THROW(by_laser.project(turned, {{0, 400}, {400, 800}, {800, 1200}, {1200, 1601}}), Error);
}

TEST(RangeProjection, LaserRowsByRankGiveEveryLaserItsOwnRowInElevationOrder) {
  SensorParams s = tinySensor();
  s.row_assignment = RowAssignment::kLaserMedian;
  // Lasers 0 and 2 share row 0 by their medians (+5, +2 deg) and row 1 (0..-10 deg) has none;
  // the run order is not the elevation order.
  const Cloud cloud = pcl_smac_test::laserOrderCloud({5.0, -25.0, 2.0, -15.0}, 400, 0.5);
  const RangeImage by_median = RangeProjection(s).project(cloud);
  EXPECT_EQ(rowsOf(by_median, 0, 400), std::set<int>{0});
  EXPECT_EQ(rowsOf(by_median, 800, 1200), std::set<int>{0});
  s.row_assignment = RowAssignment::kLaserRank;
  const RangeImage by_rank = RangeProjection(s).project(cloud);
  const int expected_row[4] = {0, 3, 1, 2};
  for (int l = 0; l < 4; ++l)
    EXPECT_EQ(rowsOf(by_rank, 400u * l, 400u * l + 400u), std::set<int>{expected_row[l]}) << l;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    EXPECT_EQ(by_rank.point_pixel[i] % by_rank.width, by_median.point_pixel[i] % by_median.width) << i;
  // No pixel lost to a shared row: every row holds one laser's points.
  EXPECT_LT(by_rank.lost_points.size(), by_median.lost_points.size());
}

TEST(RangeProjection, EmptyCloudGivesAnEmptyImage) {
  const RangeImage img = RangeProjection(tinySensor()).project(Cloud());
  EXPECT_EQ(img.pixelCount(), 32u);
  EXPECT_TRUE(img.point_pixel.empty());
  for (auto p : img.pixel_point) EXPECT_EQ(p, -1);
}

TEST(RangeImageCrop, CopiesOnlyTheWindow) {
  const RangeImage img = RangeProjection(tinySensor()).project(handMadeCloud());
  const RangeImageCrop crop(img, 3, 2);
  std::vector<float> window(4 * 2 * RangeImage::kInputChannels);
  crop.copyInput(window.data());
  // Crop pixel (1, 1) is full pixel (1, 4), point 2's pixel.
  EXPECT_EQ(window[(1 * 2 + 1) * RangeImage::kInputChannels + 5], 1.0f);
  EXPECT_EQ(window[(1 * 2 + 1) * RangeImage::kInputChannels + 0], img.input[12 * RangeImage::kInputChannels]);
  std::vector<std::int32_t> idx(8);
  crop.copyPlane(img.pixel_point, 1, idx.data());
  EXPECT_EQ(idx, (std::vector<std::int32_t>{0, -1, -1, 2, -1, -1, -1, -1}));
  EXPECT_THROW(RangeImageCrop(img, 7, 2), Error);
  EXPECT_THROW(RangeImageCrop(img, -1, 2), Error);
}

TEST(RangeProjection, RealScanMapsAreConsistent) {
  PCL_SMAC_REQUIRE_SHARED(path, "semantickitti/sequences/00/velodyne/000000.bin");
  Cloud c;
  readBin(path, c);
  const RangeImage img = RangeProjection(SensorParams::hdl64()).project(c);
  ASSERT_EQ(img.height, 64);
  ASSERT_EQ(img.width, 2048);
  std::size_t occupied = 0;
  for (std::size_t p = 0; p < img.pixelCount(); ++p) {
    const auto i = img.pixel_point[p];
    if (i < 0) continue;
    ++occupied;
    EXPECT_EQ(img.point_pixel[i], static_cast<std::int32_t>(p));
  }
  EXPECT_EQ(occupied + img.lost_points.size() + img.skipped_points, c.size());
  // Every point that lost its pixel lost it to a closer (or equally close) point.
  for (auto i : img.lost_points) {
    const auto& p = c[i];
    EXPECT_LE(img.range[img.point_pixel[i]], std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z) + 1e-4f);
  }
  // SemanticKITTI's HDL-64E frames fill roughly three quarters of the 64 x 2048 image.
  EXPECT_GT(occupied, img.pixelCount() * 6 / 10);
  EXPECT_LT(img.out_of_fov_points, c.size() / 100);
}
