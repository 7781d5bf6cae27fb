#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <random>

#include <gtest/gtest.h>

#include "pcl_smac/core/error.h"
#include "pcl_smac/core/range/laser_fit.h"
#include "pcl_smac/core/range/sensor.h"
#include "test_support.h"

using namespace pcl_smac;

namespace {

SensorParams fittedLike() {
  SensorParams s = SensorParams::hdl64();
  s.name = "fitted";
  for (int l = 0; l < 64; ++l)
    s.lasers.push_back({2.5 - 0.4 * l, 0.2 - 0.001 * l, 0.01 * l, -0.02, 2000 + l, 0.01 * (l % 7), {0.0, 0.25 * (l % 3), 1.0}});
  s.remission_transfer[10] = {{0.0, 0.1, 0.3}, {0.0, 0.0, 0.5}};
  s.remission_transfer[40] = {{0.05, 0.2}, {0.1, 0.4}};
  s.remission_by_range = {{2.5, 0.94, 0.041}, {32.5, 0.81, 0.152}, {77.5, 0.3, 0.9}};
  return s;
}

}  // namespace

TEST(SensorCalibration, WrittenFileLoadsBackToTheSameValues) {
  pcl_smac_test::ScratchDir dir;
  const SensorParams s = fittedLike();
  writeSensorFile(dir.file("fitted.yaml"), s, {"a header line"});
  const SensorParams r = SensorParams::load(dir.file("fitted.yaml"));
  EXPECT_EQ(r.name, "fitted");
  EXPECT_EQ(r.height, s.height);
  EXPECT_DOUBLE_EQ(r.fov_down_deg, s.fov_down_deg);
  ASSERT_EQ(r.lasers.size(), 64u);
  const double tol = 1e-8;  // 9 significant digits
  for (int l = 0; l < 64; ++l) {
    EXPECT_NEAR(r.lasers[l].elevation_deg, s.lasers[l].elevation_deg, tol * 30);
    EXPECT_NEAR(r.lasers[l].origin_z, s.lasers[l].origin_z, tol);
    EXPECT_NEAR(r.lasers[l].sin_deg, s.lasers[l].sin_deg, tol);
    EXPECT_EQ(r.lasers[l].firings, s.lasers[l].firings);
    EXPECT_NEAR(r.lasers[l].drop_rate, s.lasers[l].drop_rate, tol);
    EXPECT_EQ(r.lasers[l].sector_drop, s.lasers[l].sector_drop);
  }
  ASSERT_EQ(r.remission_transfer.size(), 2u);
  EXPECT_EQ(r.remission_transfer.at(10).to, s.remission_transfer.at(10).to);
  ASSERT_EQ(r.remission_by_range.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(r.remission_by_range[i].range, s.remission_by_range[i].range);
    EXPECT_DOUBLE_EQ(r.remission_by_range[i].gain, s.remission_by_range[i].gain);
    EXPECT_DOUBLE_EQ(r.remission_by_range[i].zero, s.remission_by_range[i].zero);
  }
  ASSERT_EQ(r.beam_elevations_deg.size(), s.beam_elevations_deg.size());
  for (std::size_t i = 0; i < s.beam_elevations_deg.size(); ++i)
    EXPECT_NEAR(r.beam_elevations_deg[i], s.beam_elevations_deg[i], tol * 30);
}

TEST(SensorCalibration, RemissionByRangeInterpolatesAndHoldsBeyondItsRows) {
  SensorParams s;
  EXPECT_DOUBLE_EQ(s.remissionAtRange(60.0).gain, 1.0);  // no table: no dependence on range
  EXPECT_DOUBLE_EQ(s.remissionAtRange(60.0).zero, 0.0);
  s.remission_by_range = {{10.0, 1.0, 0.0}, {30.0, 0.6, 0.2}, {50.0, 0.4, 0.6}};
  EXPECT_DOUBLE_EQ(s.remissionAtRange(2.0).gain, 1.0);
  EXPECT_DOUBLE_EQ(s.remissionAtRange(20.0).gain, 0.8);
  EXPECT_DOUBLE_EQ(s.remissionAtRange(20.0).zero, 0.1);
  EXPECT_DOUBLE_EQ(s.remissionAtRange(30.0).gain, 0.6);
  EXPECT_DOUBLE_EQ(s.remissionAtRange(45.0).zero, 0.5);
  EXPECT_DOUBLE_EQ(s.remissionAtRange(90.0).gain, 0.4);
  EXPECT_DOUBLE_EQ(s.remissionAtRange(90.0).zero, 0.6);
}

TEST(SensorCalibration, RemissionTransferInterpolatesAndClamps) {
  const RemissionTransfer t{{0.0, 0.1, 0.3}, {0.0, 0.0, 0.5}};
  EXPECT_DOUBLE_EQ(t.apply(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(t.apply(0.05), 0.0);   // the lower half maps to exactly 0
  EXPECT_DOUBLE_EQ(t.apply(0.2), 0.25);
  EXPECT_DOUBLE_EQ(t.apply(0.9), 0.5);
}

// The indexed transfer the simulator uses gives exactly what RemissionTransfer::apply gives:
// on the quantiles themselves, between them, outside them, with repeated quantiles (a class
// whose remission is often exactly 0) and with few bins for many quantiles.
TEST(SensorCalibration, IndexedRemissionTransferEqualsApply) {
  RemissionTransfer t;
  std::uint64_t state = 12345;
  const auto uniform = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) * (1.0 / 9007199254740992.0);
  };
  for (int i = 0; i < 101; ++i) {
    t.from.push_back(i < 40 ? 0.0 : 0.002 * (i - 40) * (i - 40) / 10.0);
    t.to.push_back(i < 45 ? 0.0 : 0.01 * (i - 45));
  }
  for (int bins : {1, 7, 1024}) {
    const RemissionTransferTable table(t, bins);
    for (const double q : t.from) {
      EXPECT_EQ(table.apply(q), t.apply(q)) << q;
      EXPECT_EQ(table.apply(std::nextafter(q, 1.0)), t.apply(std::nextafter(q, 1.0))) << q;
      EXPECT_EQ(table.apply(std::nextafter(q, -1.0)), t.apply(std::nextafter(q, -1.0))) << q;
    }
    for (int i = 0; i < 20000; ++i) {
      const double v = -0.1 + 1.2 * uniform() * t.from.back();
      ASSERT_EQ(table.apply(v), t.apply(v)) << "bins " << bins << ", value " << v;
    }
  }
  const RemissionTransfer flat{{0.2, 0.2}, {0.1, 0.6}};  // no range to index: the plain search
  EXPECT_EQ(RemissionTransferTable(flat).apply(0.2), flat.apply(0.2));
  EXPECT_EQ(RemissionTransferTable(flat).apply(0.5), flat.apply(0.5));
}

TEST(SensorCalibration, BadFittedFilesAreRefusedNamingTheFile) {
  pcl_smac_test::ScratchDir dir;
  SensorParams few = fittedLike();
  few.lasers.resize(40);
  EXPECT_THROW(few.validate(), Error);
  const std::string path = dir.file("bad.yaml");
  const auto refused = [&](const std::string& text, const std::string& expect) {
    std::ofstream(path) << text;
    const std::string message = pcl_smac_test::errorOf([&] { SensorParams::load(path); });
    EXPECT_NE(message.find(path), std::string::npos) << text;
    EXPECT_NE(message.find(expect), std::string::npos) << message;
  };
  std::string lasers = "height: 4\nlasers:\n";
  for (int l = 0; l < 3; ++l) lasers += "  - [1.0, 0.1, 0, 0, 2000, 0.1]\n";
  refused(lasers, "fewer than its 4 image rows");
  refused("height: 1\nlasers:\n  - [1.0, 0.1, 0, 0]\n", "needs 6 numbers");
  refused("height: 1\nlasers:\n  - [1.0, 0.1, 0, 0, 2000.5, 0.1]\n", "whole number");
  refused("height: 1\nlasers:\n  - [1.0, 0.1, 0, 0, 2000, 1.5]\n", "drop_rate");
  refused("height: 1\nlasers:\n  - [1.0, 5.0, 0, 0, 2000, 0.1]\n", "origin_z");
  refused("height: 1\nlasers: 7\n", "'lasers' must be a list");
  refused("height: 1\nlasers:\n  - [1.0, 0.1, 0, 0, 2000, 0.1]\nlaser_sector_drop:\n  - [0.1]\n  - [0.2]\n", "one list per laser");
  refused("height: 1\nlasers:\n  - [1.0, 0.1, 0, 0, 2000, 0.1]\nlaser_sector_drop:\n  - [0.1, 1.5]\n", "sector drops");
  refused("height: 1\nlasers:\n  - [a, b, c, d, e, f]\n", "bad sensor field");
  refused("remission_transfer:\n  10: {from: [0.1, 0.0], to: [0.0, 0.1]}\n", "ascend");
  refused("remission_transfer:\n  10: {from: [0.1, 0.2], to: [0.0]}\n", "same length");
  refused("remission_transfer:\n  10: {from: [0.1, 0.2]}\n", "needs 'from' and 'to'");
  refused("remission_transfer:\n  10: {from: [0.1, 0.2], to: [0.5, 1.5]}\n", "within [0, 1]");
  refused("remission_by_range: 3\n", "'remission_by_range' must be a list");
  refused("remission_by_range:\n  - [10, 1.0]\n", "needs 3 numbers");
  refused("remission_by_range:\n  - [30, 1.0, 0]\n  - [20, 0.5, 0.1]\n", "ascend strictly");
  refused("remission_by_range:\n  - [30, -0.5, 0]\n", "gain must be within");
  refused("remission_by_range:\n  - [30, 0.5, 1.2]\n", "zero must be within");
  refused("remission_by_range:\n  - [30, .nan, 0.1]\n", "gain must be within");
  refused("height: 1\nlasers:\n  - [1.0, 0.1, 0, 0, 2000, 0.1]\nlaser_remission_gain: [1.0, 1.1]\n", "one value per laser");
  refused("height: 1\nlasers:\n  - [1.0, 0.1, 0, 0, 2000, 0.1]\nlaser_remission_gain: [0]\n", "remission gain");
  refused("remission_parity: -0.1\n", "remission_parity");
  refused("drop_run_length: 0.5\n", "drop_run_length");
  refused("drop_run_length: .nan\n", "drop_run_length");
}

TEST(SensorCalibration, DropRunLengthIsWrittenOnlyWhenSetAndReadsBack) {
  pcl_smac_test::ScratchDir dir;
  SensorParams s = fittedLike();
  writeSensorFile(dir.file("plain.yaml"), s);
  EXPECT_EQ(SensorParams::load(dir.file("plain.yaml")).drop_run_length, 1.0);
  std::ifstream plain(dir.file("plain.yaml"));
  const std::string text((std::istreambuf_iterator<char>(plain)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text.find("drop_run_length"), std::string::npos);  // files of sensors without runs stay as they were
  EXPECT_EQ(text.find("remission_parity"), std::string::npos);
  EXPECT_EQ(text.find("laser_rows"), std::string::npos);
  EXPECT_EQ(SensorParams::load(dir.file("plain.yaml")).row_assignment, RowAssignment::kByElevation);
  s.drop_run_length = 8.5;
  s.remission_parity = 0.1;
  s.row_assignment = RowAssignment::kLaserMedian;
  writeSensorFile(dir.file("runs.yaml"), s);
  EXPECT_EQ(SensorParams::load(dir.file("runs.yaml")).drop_run_length, 8.5);
  EXPECT_EQ(SensorParams::load(dir.file("runs.yaml")).remission_parity, 0.1);
  EXPECT_EQ(SensorParams::load(dir.file("runs.yaml")).row_assignment, RowAssignment::kLaserMedian);
  s.row_assignment = RowAssignment::kLaserRank;
  writeSensorFile(dir.file("rank.yaml"), s);
  EXPECT_EQ(SensorParams::load(dir.file("rank.yaml")).row_assignment, RowAssignment::kLaserRank);
}

TEST(SensorCalibration, LaserRemissionGainsReadBackAndAreWrittenOnlyWhenSet) {
  pcl_smac_test::ScratchDir dir;
  SensorParams s = fittedLike();
  writeSensorFile(dir.file("plain.yaml"), s);
  std::ifstream plain(dir.file("plain.yaml"));
  const std::string text((std::istreambuf_iterator<char>(plain)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text.find("laser_remission_gain"), std::string::npos);
  for (int l = 0; l < 64; ++l) s.lasers[l].remission_gain = 0.5 + 0.01 * l;
  writeSensorFile(dir.file("gains.yaml"), s);
  const SensorParams r = SensorParams::load(dir.file("gains.yaml"));
  for (int l = 0; l < 64; ++l) EXPECT_NEAR(r.lasers[l].remission_gain, 0.5 + 0.01 * l, 1e-9) << l;
}

TEST(SensorCalibration, FitRecoversTheLasersRemissionGainsFromTheReturnsAlone) {
  // Four lasers 0.4 deg apart sweep a wall 10 m away whose brightness varies along it; each
  // laser sees it through its own gain.
  const double gain[4] = {1.2, 0.8, 1.0, 1.3};
  const int firings = 2000;
  Cloud cloud;
  for (int l = 0; l < 4; ++l)
    for (int k = 0; k < firings; ++k) {
      const double yaw = std::remainder((k + 0.5) * 2.0 * M_PI / firings, 2.0 * M_PI);
      const double el = (1.0 - 0.4 * l) * M_PI / 180.0, range = 10.0;
      const double albedo = 0.3 + 0.1 * std::sin(7.0 * yaw) + 0.05 * std::cos(23.0 * yaw);
      cloud.push_back(pcl::PointXYZI(static_cast<float>(range * std::cos(el) * std::cos(yaw)),
                                     static_cast<float>(range * std::cos(el) * std::sin(yaw)),
                                     static_cast<float>(range * std::sin(el)), static_cast<float>(gain[l] * albedo)));
    }
  const std::vector<double> fitted = fitLaserRemissionGains({cloud, Cloud()}, 4);
  ASSERT_EQ(fitted.size(), 4u);
  const double mean = std::pow(gain[0] * gain[1] * gain[2] * gain[3], 0.25);
  for (int l = 0; l < 4; ++l) EXPECT_NEAR(fitted[l], gain[l] / mean, 0.01) << l;
  EXPECT_THROW(fitLaserRemissionGains({Cloud()}, 4), Error);
}

TEST(SensorCalibration, FitRecoversTheAlternationOfConsecutiveFirings) {
  // Two lasers sweep a wall 10 m away whose brightness varies slowly along it; odd firings
  // return e^0.1 brighter than the wall, even ones e^-0.1 darker, with a little noise.
  const int firings = 2000;
  std::vector<LaserGeometry> lasers(2);
  for (auto& l : lasers) l.firings = firings;
  const auto sweep = [&](double parity) {
    Cloud cloud;
    for (int l = 0; l < 2; ++l)
      for (int k = 0; k < firings; ++k) {
        const double yaw = std::remainder((k + 0.5) * 2.0 * M_PI / firings, 2.0 * M_PI);
        const double el = (1.0 - 0.4 * l) * M_PI / 180.0, range = 10.0;
        const double albedo = 0.3 + 0.1 * std::sin(7.0 * yaw);
        const double noise = 1.0 + 0.05 * std::sin(12345.678 * (k + 1) * (l + 1));  // deterministic, uncorrelated
        cloud.push_back(pcl::PointXYZI(static_cast<float>(range * std::cos(el) * std::cos(yaw)),
                                       static_cast<float>(range * std::cos(el) * std::sin(yaw)), static_cast<float>(range * std::sin(el)),
                                       static_cast<float>(albedo * noise * std::exp(k % 2 ? parity : -parity))));
      }
    return cloud;
  };
  EXPECT_NEAR(fitRemissionParity({sweep(0.1)}, lasers), 0.1, 0.01);
  EXPECT_LT(fitRemissionParity({sweep(0.0)}, lasers), 0.01);
  EXPECT_EQ(fitRemissionParity({Cloud()}, lasers), 0.0);
}

TEST(SensorCalibration, FitRecoversTheRangeNoiseAlongTheLasers) {
  // Four lasers sweeping a round wall 8 m away (one range per laser), ranges with Gaussian
  // noise of std s: the fit reads s back; a wall beyond the range limit gives no triple.
  const auto sweep = [](double radius, double s, unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> noise(0.0, s);
    Cloud cloud;
    for (int l = 0; l < 4; ++l)
      for (int k = 0; k < 2000; ++k) {
        const double yaw = std::remainder((k + 0.5) * 2.0 * M_PI / 2000, 2.0 * M_PI), el = (-5.0 * l) * M_PI / 180.0;
        const double r = radius / std::cos(el) + noise(rng);
        cloud.push_back(pcl::PointXYZI(static_cast<float>(r * std::cos(el) * std::cos(yaw)),
                                       static_cast<float>(r * std::cos(el) * std::sin(yaw)),
                                       static_cast<float>(r * std::sin(el)), 0.1f));
      }
    return cloud;
  };
  EXPECT_NEAR(fitRangeNoise({sweep(8.0, 0.01, 1)}), 0.01, 0.0008);
  EXPECT_NEAR(fitRangeNoise({sweep(8.0, 0.02, 2), sweep(8.0, 0.02, 3)}), 0.02, 0.0015);
  EXPECT_LT(fitRangeNoise({sweep(8.0, 0.0, 4)}), 1e-4);
  EXPECT_EQ(fitRangeNoise({sweep(12.0, 0.01, 5)}), 0.0);  // beyond the 10 m limit
  EXPECT_NEAR(fitRangeNoise({sweep(12.0, 0.01, 5)}, 15.0), 0.01, 0.0008);
  EXPECT_EQ(fitRangeNoise({Cloud()}), 0.0);
}

TEST(SensorCalibration, FitRecoversTheLasersOfASyntheticSweep) {
  // Four lasers, each a full sweep from azimuth 0 in KITTI's order, seen from the frame
  // origin: elevation a + b sin + c cos + (180 / pi) z / r at ranges that vary with azimuth.
  const double a[4] = {2.0, 1.0, -5.0, -20.0}, z[4] = {0.2, 0.2, 0.12, 0.1};
  const double b = 0.3, c = -0.1;
  const int firings = 1800;
  Cloud cloud;
  for (int l = 0; l < 4; ++l)
    for (int k = 0; k < firings; ++k) {
      const double yaw = std::remainder((k + 0.5) * 2.0 * M_PI / firings, 2.0 * M_PI);
      const double range = 8.0 + 6.0 * std::sin(3.0 * yaw) + 0.01 * l;
      const double el = (a[l] + b * std::sin(yaw) + c * std::cos(yaw)) * M_PI / 180.0 + z[l] / range;
      cloud.push_back(pcl::PointXYZI(static_cast<float>(range * std::cos(el) * std::cos(yaw)),
                                     static_cast<float>(range * std::cos(el) * std::sin(yaw)),
                                     static_cast<float>(range * std::sin(el)), 0.1f));
    }
  const LaserFit fit = fitLasers({cloud, Cloud()}, 4, {"good", "empty"});
  EXPECT_EQ(fit.scans_used, 1);
  ASSERT_EQ(fit.skipped.size(), 1u);
  EXPECT_NE(fit.skipped[0].find("empty"), std::string::npos);
  ASSERT_EQ(fit.lasers.size(), 4u);
  for (int l = 0; l < 4; ++l) {
    EXPECT_NEAR(fit.lasers[l].elevation_deg, a[l], 0.01) << l;
    EXPECT_NEAR(fit.lasers[l].sin_deg, b, 0.01) << l;
    EXPECT_NEAR(fit.lasers[l].cos_deg, c, 0.01) << l;
    // The small-angle form z / r of the offset is exact to within a few millimetres here.
    EXPECT_NEAR(fit.lasers[l].origin_z, z[l], 0.01) << l;
    EXPECT_EQ(fit.lasers[l].firings, firings);
    EXPECT_LT(fit.residual_deg[l], 0.02);
    EXPECT_GT(fit.spread_deg[l], 0.2);  // the raw elevation does vary along the sweep
    EXPECT_DOUBLE_EQ(fit.points_per_scan[l], firings);
  }
  EXPECT_THROW(fitLasers({Cloud()}, 4), Error);
}

TEST(SensorCalibration, QuantilesInterpolate) {
  EXPECT_EQ(quantiles({3.0, 1.0, 2.0}, 3), (std::vector<double>{1.0, 2.0, 3.0}));
  EXPECT_EQ(quantiles({0.0, 1.0}, 5), (std::vector<double>{0.0, 0.25, 0.5, 0.75, 1.0}));
  EXPECT_TRUE(quantiles({}, 5).empty());
}

TEST(SensorCalibration, TransferFittedUnderTheAlternationGivesTheRealQuantilesAfterIt) {
  // Simulated raw values spread uniformly; real values of a class (log-normal around 0.28,
  // log spread 0.25) that already carry an alternation of e^+-0.1.
  std::vector<double> simulated, real;
  std::mt19937 rng(1);
  std::normal_distribution<double> normal;
  for (int i = 0; i < 20000; ++i) simulated.push_back(0.05 + 0.3 * (i + 0.5) / 20000.0);
  for (int i = 0; i < 20000; ++i) real.push_back(0.28 * std::exp(0.25 * normal(rng) + (i % 2 ? 0.1 : -0.1)));
  const std::vector<double> real_q = quantiles(real, 101);
  auto worst = [&](const RemissionTransfer& t) {
    std::vector<double> out;
    for (std::size_t i = 0; i < simulated.size(); ++i)
      out.push_back(std::clamp(t.apply(simulated[i]) * std::exp((i % 2 ? 1 : -1) * 0.1), 0.0, 1.0));
    const std::vector<double> q = quantiles(out, 101);
    double e = 0.0;
    for (std::size_t k = 5; k <= 95; ++k) e = std::max(e, std::abs(q[k] - real_q[k]));  // the inner 90 %
    return e;
  };
  const RemissionTransfer plain = fitRemissionTransfer(simulated, real, 101);
  const RemissionTransfer fitted = fitRemissionTransfer(simulated, real, 101, 0.1);
  EXPECT_EQ(plain.to, real_q);  // without the alternation: the plain quantile match
  EXPECT_GT(worst(plain), 0.01);    // the alternation on top widens it
  EXPECT_LT(worst(fitted), 0.004);  // the fit takes it out
  EXPECT_TRUE(std::is_sorted(fitted.to.begin(), fitted.to.end()));
}
