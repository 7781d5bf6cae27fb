// RangeImageStatistics, the histograms and the realism checks on small clouds whose answers
// are known: a fill profile, per-laser elevations of clouds built in laser order, TV
// distances, zero-return shares, ray drop.
#include <cmath>

#include <gtest/gtest.h>

#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/range/laser_runs.h"
#include "pcl_smac/sim/scan_statistics.h"
#include "test_support.h"

namespace pcl_smac::sim {
namespace {

using pcl_smac_test::polarPoint;

// A small image with the HDL-64E's field of view: 8 rows of 3.5 deg, 64 columns.
SensorParams smallSensor() {
  SensorParams s = SensorParams::hdl64();
  s.height = 8;
  s.width = 64;
  s.beam_elevations_deg.clear();
  return s;
}

// Elevation of a row's centre and azimuth (atan2(y, x), degrees) of a column's centre.
double rowCentre(const SensorParams& s, int row) {
  return s.fov_up_deg - (row + 0.5) * (s.fov_up_deg - s.fov_down_deg) / s.height;
}
double columnCentre(const SensorParams& s, int col) { return -((col + 0.5) / s.width * 2.0 - 1.0) * 180.0; }

// `lasers` sweeps in laser order (pcl_smac_test::laserOrderCloud), laser l at rowCentre(l).
Cloud laserOrderCloud(const SensorParams& s, int lasers, int points, double amplitude) {
  std::vector<double> elevations;
  for (int l = 0; l < lasers; ++l) elevations.push_back(rowCentre(s, l));
  return pcl_smac_test::laserOrderCloud(elevations, points, amplitude);
}

TEST(LaserRunsOrder, SplitsACloudInLaserOrderIntoItsLasers) {
  const SensorParams s = smallSensor();
  const std::vector<LaserRun> runs = splitLaserRuns(laserOrderCloud(s, 8, 500, 0.3));
  ASSERT_EQ(runs.size(), 8u);
  for (std::size_t l = 0; l < runs.size(); ++l) {
    EXPECT_EQ(runs[l].begin, 500u * l);
    EXPECT_EQ(runs[l].size(), 500u);
  }
}

TEST(LaserElevations, MedianAndSpreadOfEachLaser) {
  const SensorParams s = smallSensor();
  const ClassConfig config = ClassConfig::loadDefault();
  RangeImageStatistics stats(s);
  // Elevation = centre + 0.5 sin(azimuth) over evenly spread azimuths: median at the
  // centre, standard deviation 0.5 / sqrt(2).
  stats.add(laserOrderCloud(s, 8, 400, 0.5), {}, config);
  stats.add(laserOrderCloud(s, 7, 400, 0.5), {}, config);  // a laser short: left out
  EXPECT_EQ(stats.scans(), 2u);
  EXPECT_EQ(stats.laserScans(), 1u);
  const std::vector<LaserElevation> el = stats.laserElevations();
  ASSERT_EQ(el.size(), 8u);
  for (int l = 0; l < 8; ++l) {
    EXPECT_NEAR(el[l].median_deg, rowCentre(s, l), 1e-4) << l;
    EXPECT_NEAR(el[l].std_deg, 0.5 / std::sqrt(2.0), 1e-4) << l;
    EXPECT_EQ(el[l].points, 400u);
  }
}

// One laser's ring at elevation 0 (horizontal range = range), swept as a KITTI .bin stores it,
// whose range grows by 1 m over the sweep from the azimuth `start_deg` on: the seam is there.
Cloud ringWithSeamAt(double start_deg) {
  Cloud c;
  for (int i = 0; i < 400; ++i) {
    const double u = (i + 0.5) * 360.0 / 400;
    const double az = u < 180.0 ? u : u - 360.0;
    c.push_back(polarPoint(10.0 + std::fmod(u - start_deg + 720.0, 360.0) / 360.0, az, 0.0));
  }
  return c;
}

TEST(LaserSeam, FindsTheJumpAheadOrBehind) {
  const LaserRun run{0, 400};
  const LaserSeam ahead = laserSeam(ringWithSeamAt(0.0), run);  // first 10.0 m, last 11.0 m
  ASSERT_TRUE(ahead.valid);
  EXPECT_NEAR(ahead.ahead_m, -1.0, 0.05);
  EXPECT_NEAR(ahead.behind_m, 0.0, 0.05);
  const LaserSeam behind = laserSeam(ringWithSeamAt(180.0), run);  // 11.0 m before the wrap, 10.0 after
  ASSERT_TRUE(behind.valid);
  EXPECT_NEAR(behind.ahead_m, 0.0, 0.05);
  EXPECT_NEAR(behind.behind_m, 1.0, 0.05);
  // Half a sweep (no wrap behind) has no seam; nor has a run shorter than the windows.
  EXPECT_FALSE(laserSeam(ringWithSeamAt(0.0), LaserRun{0, 200}).valid);
  EXPECT_FALSE(laserSeam(ringWithSeamAt(0.0), LaserRun{190, 215}).valid);
}

TEST(RangeImageStatistics, FillProfileOfAKnownImage) {
  const SensorParams s = smallSensor();
  const ClassConfig config = ClassConfig::loadDefault();
  Cloud c;
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < s.width; ++col) c.push_back(polarPoint(12.0, columnCentre(s, col), rowCentre(s, r)));
  for (int col = 0; col < s.width; col += 2) c.push_back(polarPoint(12.0, columnCentre(s, col), rowCentre(s, 5)));
  RangeImageStatistics stats(s);
  stats.add(c, {}, config);
  stats.add(Cloud(), {}, config);  // an empty scan halves every fill
  const std::vector<double> fill = stats.rowFill();
  const std::vector<double> expected{0.5, 0.5, 0.5, 0, 0, 0.25, 0, 0};
  ASSERT_EQ(fill.size(), expected.size());
  for (std::size_t r = 0; r < fill.size(); ++r) EXPECT_DOUBLE_EQ(fill[r], expected[r]) << r;
  EXPECT_DOUBLE_EQ(stats.pixelFill(), 1.75 / 8);
  EXPECT_EQ(stats.firstImage().pixelCount(), 8u * 64u);
}

TEST(RangeImageStatistics, RayDropCountsShortGapsOnOneSurface) {
  const SensorParams s = smallSensor();
  const ClassConfig config = ClassConfig::loadDefault();
  // Row 2: 15 m everywhere but column 5 (a dropped ray), columns 20-24 (too long a gap) and
  // column 40 (a depth edge: 15 m before it, 35 m after it to the end of the row).
  Cloud c;
  for (int col = 0; col < s.width; ++col) {
    if (col == 5 || (col >= 20 && col <= 24) || col == 40) continue;
    c.push_back(polarPoint(col > 40 ? 35.0 : 15.0, columnCentre(s, col), rowCentre(s, 2)));
  }
  RangeImageStatistics stats(s);
  stats.add(c, {}, config);
  const std::vector<RayDropBin>& drop = stats.rayDrop();
  ASSERT_EQ(drop.size(), 8u);
  EXPECT_EQ(drop[1].returned, 34u);
  EXPECT_EQ(drop[1].dropped, 1u);
  EXPECT_EQ(drop[3].returned, 23u);
  EXPECT_EQ(drop[3].dropped, 0u);
  EXPECT_DOUBLE_EQ(drop[1].rate(), 1.0 / 35.0);
}

TEST(RangeImageStatistics, RayDropPerClassCountsForTheNearerNeighbour) {
  const SensorParams s = smallSensor();
  const ClassConfig config = ClassConfig::loadDefault();
  // Row 2: road (40) at 15 m in columns 0-9, building (50) at 15.3 m in columns 10-63, with
  // one dropped ray inside the road (column 4) and one at the boundary (column 10, between
  // road at 15 m and building at 15.3 m: it counts for the nearer road).
  Cloud c;
  std::vector<std::uint32_t> labels;
  for (int col = 0; col < s.width; ++col) {
    if (col == 4 || col == 10) continue;
    const bool road = col < 10;
    c.push_back(polarPoint(road ? 15.0 : 15.3, columnCentre(s, col), rowCentre(s, 2)));
    labels.push_back(encodePanoptic(road ? 40 : 50, 0));
  }
  RangeImageStatistics stats(s);
  stats.add(c, labels, config);
  stats.add(c, {}, config);  // unlabelled: counts in the range bins only
  const auto& by_class = stats.classRayDrop();
  const int road = config.toTrain(40), building = config.toTrain(50);
  ASSERT_EQ(by_class.count(road), 1u);
  ASSERT_EQ(by_class.count(building), 1u);
  EXPECT_EQ(by_class.at(road).returned, 9u);
  EXPECT_EQ(by_class.at(road).dropped, 2u);
  EXPECT_EQ(by_class.at(building).returned, 53u);
  EXPECT_EQ(by_class.at(building).dropped, 0u);
  EXPECT_EQ(stats.rayDrop()[1].dropped, 4u);
}

TEST(Histogram, QuantisedValuesLandInTheirOwnBin) {
  Histogram h(0.01, 100);
  for (int k = 0; k <= 100; ++k) h.add(static_cast<float>(k / 100.0));  // float rounding either way
  for (int k = 0; k < 99; ++k) EXPECT_EQ(h.counts()[k], 1u) << k;
  EXPECT_EQ(h.counts()[99], 2u);  // 0.99 and 1.0 (the last bin is closed)
  h.add(std::nan(""));
  h.add(-3.0);
  EXPECT_EQ(h.total(), 102u);
  EXPECT_EQ(h.counts()[0], 2u);
  EXPECT_THROW(Histogram(0.0, 10), Error);
}

TEST(Histogram, TotalVariationDistance) {
  Histogram a(0.02, 50), b(0.02, 50), empty(0.02, 50);
  for (int i = 0; i < 10; ++i) a.add(0.1);
  for (int i = 0; i < 5; ++i) b.add(0.1), b.add(0.5);
  EXPECT_DOUBLE_EQ(*totalVariation(a, b), 0.5);
  EXPECT_DOUBLE_EQ(*totalVariation(a, a), 0.0);
  Histogram c(0.02, 50);
  c.add(0.9);
  EXPECT_DOUBLE_EQ(*totalVariation(a, c), 1.0);
  EXPECT_FALSE(totalVariation(a, empty).has_value());
  EXPECT_THROW(totalVariation(a, Histogram(0.01, 100)), Error);
}

// A labelled scan with the classes of the realism checks: `n` points of each on one row,
// remission 0.3 (every other car point 0).
struct Labelled {
  Cloud cloud;
  std::vector<std::uint32_t> labels;
};
Labelled labelledScan(const SensorParams& s, bool with_terrain) {
  Labelled out;
  const std::vector<std::uint32_t> raw{10, 40, 48, 50, 70, 72};  // car road sidewalk building vegetation terrain
  int col = 0;
  for (std::size_t k = 0; k < raw.size(); ++k) {
    if (raw[k] == 72 && !with_terrain) continue;
    for (int i = 0; i < 10; ++i, ++col) {
      const float remission = raw[k] == 10 && i % 2 ? 0.0f : 0.3f;
      out.cloud.push_back(polarPoint(10.0, columnCentre(s, col), rowCentre(s, 4), remission));
      out.labels.push_back(encodePanoptic(raw[k], 0));
    }
  }
  return out;
}

TEST(RangeImageStatistics, RemissionPerClassAndZeroShare) {
  const SensorParams s = smallSensor();
  const ClassConfig config = ClassConfig::loadDefault();
  const Labelled scan = labelledScan(s, true);
  RangeImageStatistics stats(s);
  stats.add(scan.cloud, scan.labels, config);
  stats.add(scan.cloud, {}, config);  // unlabelled: all points only
  EXPECT_EQ(stats.labelledScans(), 1u);
  EXPECT_EQ(stats.remission().total(), 120u);
  EXPECT_EQ(stats.classRemission().at(1).total(), 10u);  // car
  EXPECT_DOUBLE_EQ(stats.zeroRemissionShare().at(1), 0.5);
  EXPECT_DOUBLE_EQ(stats.zeroRemissionShare().at(9), 0.0);  // road
  std::vector<std::uint32_t> short_labels(scan.labels.begin(), scan.labels.end() - 1);
  EXPECT_THROW(stats.add(scan.cloud, short_labels, config), Error);
}

TEST(RangeImageStatistics, RemissionByRangeBinsEachPointAtItsDistance) {
  const SensorParams s = smallSensor();
  const ClassConfig config = ClassConfig::loadDefault();
  RangeImageStatisticsOptions opt;
  opt.remission_range_bin_width = 10.0;
  opt.remission_range_bins = 3;  // 0-10, 10-20, >= 20
  Cloud c;
  for (int i = 0; i < 4; ++i) c.push_back(polarPoint(5.0, columnCentre(s, i), rowCentre(s, 2), 0.4f));
  for (int i = 4; i < 6; ++i) c.push_back(polarPoint(15.0, columnCentre(s, i), rowCentre(s, 2), 0.0f));
  for (int i = 6; i < 9; ++i) c.push_back(polarPoint(80.0, columnCentre(s, i), rowCentre(s, 2), 0.1f));
  RangeImageStatistics stats(s, opt);
  stats.add(c, {}, config);
  const auto& bins = stats.remissionByRange();
  ASSERT_EQ(bins.size(), 3u);
  EXPECT_EQ(bins[0].total(), 4u);
  EXPECT_EQ(bins[0].counts()[40], 4u);
  EXPECT_EQ(bins[1].total(), 2u);
  EXPECT_EQ(bins[1].counts()[0], 2u);
  EXPECT_EQ(bins[2].total(), 3u);  // the last bin is open-ended
  EXPECT_EQ(bins[2].counts()[10], 3u);
  opt.remission_range_bins = 0;
  EXPECT_THROW(RangeImageStatistics(s, opt), Error);
}

TEST(RealismChecks, PassOnIdenticalScansAndFailWhereTheyDiffer) {
  const SensorParams s = smallSensor();
  const ClassConfig config = ClassConfig::loadDefault();
  RealismThresholds th;
  th.zero_share_min_points = 10;
  const Labelled scan = labelledScan(s, true);
  RangeImageStatistics real(s), same(s), other(s);
  real.add(scan.cloud, scan.labels, config);
  same.add(scan.cloud, scan.labels, config);
  for (const RealismCheck& c : checkRealism(real, same, config, th)) {
    EXPECT_TRUE(c.pass) << c.name;
    EXPECT_DOUBLE_EQ(*c.value, 0.0) << c.name;
  }
  // No terrain, and every remission 0: the terrain TV cannot be computed, the others fail.
  Labelled dark = labelledScan(s, false);
  for (auto& p : dark.cloud) p.intensity = 0.0f;
  other.add(dark.cloud, dark.labels, config);
  std::map<std::string, RealismCheck> by_name;
  for (const RealismCheck& c : checkRealism(real, other, config, th)) by_name[c.name] = c;
  EXPECT_FALSE(by_name.at("remission TV distance, terrain").pass);
  EXPECT_FALSE(by_name.at("remission TV distance, terrain").value.has_value());
  EXPECT_DOUBLE_EQ(*by_name.at("remission TV distance, road").value, 1.0);
  EXPECT_DOUBLE_EQ(*by_name.at("zero-remission share, car: |real - simulated|").value, 0.5);
  EXPECT_FALSE(by_name.at("zero-remission share, road: |real - simulated|").pass);
  // Row 4 has 50 of 64 pixels instead of 60: 10 / 64 off in that row (over the 0.15
  // limit), 10 / 512 overall (within 0.03).
  EXPECT_NEAR(*by_name.at("row fill: largest |real - simulated| (row 4)").value, 10.0 / 64, 1e-12);
  EXPECT_FALSE(by_name.at("row fill: largest |real - simulated| (row 4)").pass);
  EXPECT_TRUE(by_name.at("pixel fill: |real - simulated|").pass);
  EXPECT_NEAR(*by_name.at("pixel fill: |real - simulated|").value, 10.0 / 512, 1e-12);
  RangeImageStatistics wide(SensorParams::hdl64());
  EXPECT_THROW(checkRealism(real, wide, config, th), Error);
}

}  // namespace
}  // namespace pcl_smac::sim
