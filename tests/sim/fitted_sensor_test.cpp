// Tests of the simulator with a fitted sensor: per-laser rays from their own origins and
// firing counts, the laser order of real scans, the remission transfer, deskewing and the
// domain randomisation.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/range/laser_fit.h"
#include "pcl_smac/core/range/laser_runs.h"
#include "pcl_smac/sim/domain_randomization.h"
#include "pcl_smac/sim/scan_statistics.h"
#include "pcl_smac/sim/simulator.h"

namespace pcl_smac::sim {
namespace {

SensorParams fittedSensor() {
  SensorParams s = SensorParams::hdl64();
  s.name = "test-fitted";
  for (int l = 0; l < 64; ++l) {
    const double el = l < 32 ? 2.4 - l * 0.34 : -8.6 - (l - 32) * 0.47;
    s.lasers.push_back({el, l < 32 ? 0.2 : 0.12, 0.0, 0.0, 1800 + 4 * l, 0.0, {}});
  }
  return s;
}

SimulatorParams paramsWith(const SensorParams& sensor) {
  SimulatorParams p;
  p.sensor = sensor;
  return p;
}

}  // namespace

TEST(FittedSensor, ScanIsInLaserOrderAndTheFitRecoversTheLasers) {
  const SensorParams sensor = fittedSensor();
  const Simulator simulator(paramsWith(sensor));
  std::vector<Cloud> scans;
  for (std::uint64_t seed : {3, 4}) scans.push_back(simulator.scan(seed).cloud);
  for (const Cloud& c : scans) EXPECT_EQ(splitLaserRuns(c).size(), 64u);
  const LaserFit fit = fitLasers(scans, 64);
  ASSERT_EQ(fit.scans_used, 2);
  for (int l = 0; l < 64; l += 9) {
    EXPECT_NEAR(fit.lasers[l].elevation_deg, sensor.lasers[l].elevation_deg, 0.02) << l;
    EXPECT_NEAR(fit.lasers[l].origin_z, sensor.lasers[l].origin_z, 0.01) << l;
    // The azimuth jitter of the firings leaves the median step at the nominal one.
    EXPECT_NEAR(fit.lasers[l].firings, sensor.lasers[l].firings, 2) << l;
    // Seen from the frame origin, a laser that fires from above it spreads over elevations.
    EXPECT_GT(fit.spread_deg[l], 0.03) << l;
  }
}

TEST(FittedSensor, LaserDropRemovesThatLasersReturns) {
  SensorParams sensor = fittedSensor();
  const auto before = splitLaserRuns(Simulator(paramsWith(sensor)).scan(5).cloud);
  sensor.lasers[40].drop_rate = 0.5;
  const auto after = splitLaserRuns(Simulator(paramsWith(sensor)).scan(5).cloud);
  ASSERT_EQ(before.size(), 64u);
  ASSERT_EQ(after.size(), 64u);
  EXPECT_EQ(after[39].size(), before[39].size());
  EXPECT_NEAR(static_cast<double>(after[40].size()) / before[40].size(), 0.5, 0.05);
}

TEST(FittedSensor, LostReturnsComeInRunsOfTheSensorsLengthAtTheSameRate) {
  SensorParams sensor = fittedSensor();
  for (int l = 30; l < 64; ++l) sensor.lasers[l].drop_rate = 0.2;
  const SimulatedScan alone = Simulator(paramsWith(sensor)).scan(5);
  sensor.drop_run_length = 12.0;
  const SimulatedScan runs = Simulator(paramsWith(sensor)).scan(5);
  sensor.drop_run_length = 1.0;
  for (auto& l : sensor.lasers) l.drop_rate = 0.0;
  const SimulatedScan none = Simulator(paramsWith(sensor)).scan(5);
  const auto lost = [&](const SimulatedScan& s) {
    return 1.0 - static_cast<double>(s.cloud.size()) / static_cast<double>(none.cloud.size());
  };
  const double rate = 0.2 * 34.0 / 64.0;  // the share of all firings the lasers drop
  EXPECT_NEAR(lost(alone), rate, 0.015);
  EXPECT_NEAR(lost(runs), rate, 0.02);
  const LostReturnRuns a = lostReturnRuns(alone.cloud, 1880), r = lostReturnRuns(runs.cloud, 1880);
  EXPECT_LT(a.meanLength(), 1.6);  // ray by ray: mostly single holes
  EXPECT_GT(r.meanLength(), 6.0);
  EXPECT_LT(r.runs * 3, a.runs);   // far fewer, longer holes
}

TEST(FittedSensor, ALasersRemissionGainScalesItsReturnsOnly) {
  SensorParams sensor = fittedSensor();
  const SimulatedScan plain = Simulator(paramsWith(sensor)).scan(5);
  sensor.lasers[40].remission_gain = 0.5;
  const SimulatedScan dim = Simulator(paramsWith(sensor)).scan(5);
  ASSERT_EQ(plain.cloud.size(), dim.cloud.size());
  const auto runs = splitLaserRuns(plain.cloud);
  ASSERT_EQ(runs.size(), 64u);
  std::size_t scaled = 0;
  for (std::size_t i = 0; i < plain.cloud.size(); ++i) {
    ASSERT_EQ(plain.cloud[i].getVector3fMap(), dim.cloud[i].getVector3fMap()) << i;
    const float a = plain.cloud[i].intensity, b = dim.cloud[i].intensity;
    if (i >= runs[40].begin && i < runs[40].end) {
      if (a < 0.99f) {
        EXPECT_NEAR(b, 0.5f * a, 0.0076f) << "point " << i;  // both rounded to KITTI's 0.01 steps
      }
      scaled += a > 0.05f;
    } else {
      EXPECT_EQ(a, b) << "point " << i;
    }
  }
  EXPECT_GT(scaled, 500u);
}

TEST(FittedSensor, ConsecutiveFiringsAlternateInRemissionByTheParity) {
  SensorParams sensor = fittedSensor();
  const SimulatedScan plain = Simulator(paramsWith(sensor)).scan(5);
  sensor.remission_parity = 0.1;
  const SimulatedScan alternating = Simulator(paramsWith(sensor)).scan(5);
  ASSERT_EQ(plain.cloud.size(), alternating.cloud.size());
  // Per point the ratio is e^0.1 or e^-0.1 (rounded to 0.01 steps); both come up about equally.
  std::size_t up = 0, down = 0;
  for (std::size_t i = 0; i < plain.cloud.size(); ++i) {
    ASSERT_EQ(plain.cloud[i].getVector3fMap(), alternating.cloud[i].getVector3fMap()) << i;
    const float a = plain.cloud[i].intensity, b = alternating.cloud[i].intensity;
    if (a < 0.2f || a > 0.8f) continue;
    if (std::abs(b - a * std::exp(0.1f)) < 0.011f) ++up;
    else if (std::abs(b - a * std::exp(-0.1f)) < 0.011f) ++down;
    else ADD_FAILURE() << "point " << i << ": " << a << " -> " << b;
  }
  EXPECT_GT(up, 1000u);
  EXPECT_NEAR(static_cast<double>(up) / static_cast<double>(up + down), 0.5, 0.05);
  // The fit reads it back from the scans.
  std::vector<Cloud> scans{alternating.cloud};
  EXPECT_GT(fitRemissionParity(scans, sensor.lasers), 0.07);
  EXPECT_LT(fitRemissionParity({plain.cloud}, sensor.lasers), 0.03);
}

TEST(FittedSensor, TheParityActsOnTheTransferredRemissionWhereTheFitMeasuresIt) {
  // The shipped sensor: its transfers stretch some classes (road) and squeeze others, which
  // would amplify or damp an alternation of the raw remission before them.
  SensorParams sensor = SensorParams::preset("hdl64");
  ASSERT_FALSE(sensor.remission_transfer.empty());
  const SensorParams plain = sensor;
  sensor.remission_parity = 0.1;
  std::vector<Cloud> scans, plain_scans;
  for (std::uint64_t seed = 3; seed <= 5; ++seed) {
    SimulatorParams p = paramsWith(sensor), q = paramsWith(plain);
    p.deskew = q.deskew = true;
    scans.push_back(Simulator(p).scan(seed).cloud);
    plain_scans.push_back(Simulator(q).scan(seed).cloud);
  }
  // Per return: the plain sensor's (transferred) remission times e^+-0.1.
  ASSERT_EQ(scans[0].size(), plain_scans[0].size());
  std::size_t checked = 0;
  for (std::size_t i = 0; i < scans[0].size(); ++i) {
    const float a = plain_scans[0][i].intensity, b = scans[0][i].intensity;
    if (a < 0.1f || a > 0.8f) continue;
    const float tolerance = 0.005f * std::exp(0.1f) + 0.0051f;  // both sides rounded to 0.01 steps
    ASSERT_LT(std::min(std::abs(b - a * std::exp(0.1f)), std::abs(b - a * std::exp(-0.1f))), tolerance) << "point " << i;
    ++checked;
  }
  EXPECT_GT(checked, 10000u);
  // The fit reads back the amplitude that was set, from the returns alone.
  EXPECT_NEAR(fitRemissionParity(scans, sensor.lasers), 0.1, 0.015);
}

TEST(FittedSensor, RemissionTransferReshapesAClassOnly) {
  SensorParams sensor = fittedSensor();
  // A scan with parked cars in view.
  std::uint64_t seed = 6;
  SimulatedScan plain = Simulator(paramsWith(sensor)).scan(seed);
  const auto parkedCars = [](const SimulatedScan& s) {
    return std::count_if(s.labels.begin(), s.labels.end(), [](std::uint32_t l) { return (l & 0xFFFFu) == 10; });
  };
  while (parkedCars(plain) < 2000 && seed < 20) plain = Simulator(paramsWith(sensor)).scan(++seed);
  // Cars: the lower half of the simulated remission becomes exactly 0, as on real cars.
  sensor.remission_transfer[10] = {{0.0, 0.12, 1.0}, {0.0, 0.0, 1.0}};
  const SimulatedScan mapped = Simulator(paramsWith(sensor)).scan(seed);
  ASSERT_EQ(plain.cloud.size(), mapped.cloud.size());
  std::size_t cars = 0, zero_before = 0, zero_after = 0;
  for (std::size_t i = 0; i < plain.cloud.size(); ++i) {
    const std::uint32_t semantic = plain.labels[i] & 0xFFFFu;
    if (semantic != 10) {
      EXPECT_EQ(plain.cloud[i].intensity, mapped.cloud[i].intensity);
      continue;
    }
    ++cars;
    zero_before += plain.cloud[i].intensity == 0.0f;
    zero_after += mapped.cloud[i].intensity == 0.0f;
  }
  ASSERT_GT(cars, 500u);
  EXPECT_GT(zero_after, zero_before + cars / 10);
}

TEST(FittedSensor, RemissionByRangeDarkensAndZeroesReturnsByTheirRange) {
  SensorParams sensor = fittedSensor();
  const SimulatedScan plain = Simulator(paramsWith(sensor)).scan(7);
  sensor.remission_by_range = {{0.0, 1.0, 0.0}};  // a table that changes nothing
  const SimulatedScan same = Simulator(paramsWith(sensor)).scan(7);
  ASSERT_EQ(plain.cloud.size(), same.cloud.size());
  for (std::size_t i = 0; i < plain.cloud.size(); ++i) ASSERT_EQ(plain.cloud[i].intensity, same.cloud[i].intensity) << i;
  // Near returns keep their remission; beyond 30 m half of them are 0 and the rest halved.
  sensor.remission_by_range = {{29.0, 1.0, 0.0}, {30.0, 0.5, 0.5}};
  const SimulatedScan far = Simulator(paramsWith(sensor)).scan(7);
  ASSERT_EQ(plain.cloud.size(), far.cloud.size());
  std::size_t far_points = 0, far_zeros = 0, far_plain_zeros = 0;
  for (std::size_t i = 0; i < plain.cloud.size(); ++i) {
    ASSERT_EQ(plain.labels[i], far.labels[i]);
    ASSERT_EQ(plain.cloud[i].getVector3fMap(), far.cloud[i].getVector3fMap()) << i;
    const double r = plain.cloud[i].getVector3fMap().norm();
    const float a = plain.cloud[i].intensity, b = far.cloud[i].intensity;
    if (r < 28.5) {
      EXPECT_EQ(a, b) << "point " << i << " at " << r << " m";
    } else if (r > 30.5) {
      ++far_points;
      far_plain_zeros += a == 0.0f;
      far_zeros += b == 0.0f;
      if (b != 0.0f) {
        EXPECT_NEAR(b, 0.5f * a, 0.0051f) << "point " << i;  // KITTI's 0.01 steps
      }
    }
  }
  ASSERT_GT(far_points, 2000u);
  const double added = static_cast<double>(far_zeros - far_plain_zeros) / static_cast<double>(far_points - far_plain_zeros);
  EXPECT_NEAR(added, 0.5, 0.05);
}

TEST(FittedSensor, DeskewingMovesPointsOnlyWhenTheEgoMoves) {
  SimulatorParams p = paramsWith(fittedSensor());
  p.ego_speed_min = p.ego_speed_max = 10.0;
  p.rolling_shutter = true;  // the same firing times with and without deskewing
  const SimulatedScan raw = Simulator(p).scan(7);
  p.deskew = true;
  const SimulatedScan deskewed = Simulator(p).scan(7);
  ASSERT_EQ(raw.cloud.size(), deskewed.cloud.size());  // same rays, same hits
  double moved = 0.0;
  for (std::size_t i = 0; i < raw.cloud.size(); ++i)
    moved += (raw.cloud[i].getVector3fMap() - deskewed.cloud[i].getVector3fMap()).norm();
  EXPECT_GT(moved / raw.cloud.size(), 0.1);  // up to one sweep of ego travel, 1 m
  p.ego_speed_min = p.ego_speed_max = 0.0;
  p.deskew = false;
  p.rolling_shutter = true;
  const SimulatedScan parked = Simulator(p).scan(7);
  p.deskew = true;
  const SimulatedScan parked_deskewed = Simulator(p).scan(7);
  ASSERT_EQ(parked.cloud.size(), parked_deskewed.cloud.size());
  for (std::size_t i = 0; i < parked.cloud.size(); i += 97)
    EXPECT_LT((parked.cloud[i].getVector3fMap() - parked_deskewed.cloud[i].getVector3fMap()).norm(), 1e-3f);
}

// SemanticKITTI's scans are deskewed to mid-sweep, when the sensor faces forward, and a sweep
// starts and ends facing backwards: a moving scan's ground rings are continuous ahead and jump by
// the sweep's travel behind, rear-left (fired first) farther than rear-right (fired last).
TEST(FittedSensor, DeskewedScansHaveTheirSeamBehindAsKittisDo) {
  SimulatorParams p = paramsWith(fittedSensor());
  p.ego_speed_min = p.ego_speed_max = 10.0;  // 1 m per sweep
  p.deskew = true;
  const Cloud cloud = Simulator(p).scan(7).cloud;
  RangeImageStatistics statistics(p.sensor);
  statistics.add(cloud, {}, ClassConfig::loadDefault());
  ASSERT_EQ(statistics.seams().size(), 1u);
  EXPECT_LT(std::abs(statistics.seams()[0].ahead_m), 0.15);
  EXPECT_NEAR(statistics.seams()[0].behind_m, 1.0, 0.3);
  // The frame is the one at mid-sweep: returns ahead stay where they were fired from, those
  // behind move by half a sweep's travel (0.5 m), forwards or backwards.
  p.deskew = false;
  p.rolling_shutter = true;  // the same firing times, each point in its own firing's frame
  const Cloud raw = Simulator(p).scan(7).cloud;
  ASSERT_EQ(raw.size(), cloud.size());
  double ahead = 0.0, behind = 0.0;
  int n_ahead = 0, n_behind = 0;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const double yaw = std::abs(std::atan2(raw[i].y, raw[i].x)), moved = (raw[i].getVector3fMap() - cloud[i].getVector3fMap()).norm();
    if (yaw < 0.1) ahead += moved, ++n_ahead;
    if (yaw > M_PI - 0.1) behind += moved, ++n_behind;
  }
  ASSERT_GT(n_ahead, 100);
  ASSERT_GT(n_behind, 100);
  EXPECT_LT(ahead / n_ahead, 0.05);
  EXPECT_NEAR(behind / n_behind, 0.5, 0.1);
}

TEST(FittedSensor, DomainRandomisationIsDeterministicAndBounded) {
  const SimulatorParams base = paramsWith(fittedSensor());
  const DomainRandomization dr;
  const SimulatorParams a = randomizedParams(base, dr, 11), b = randomizedParams(base, dr, 11),
                        c = randomizedParams(base, dr, 12);
  EXPECT_EQ(a.sensor.mount_height, b.sensor.mount_height);
  EXPECT_NE(a.sensor.mount_height, c.sensor.mount_height);
  EXPECT_LE(std::abs(a.sensor.mount_height - base.sensor.mount_height), dr.mount_height);
  EXPECT_LE(std::abs(a.sensor.mount_pitch_deg), dr.mount_pitch_deg);
  for (std::size_t l = 0; l < a.sensor.lasers.size(); ++l)
    EXPECT_LE(std::abs(a.sensor.lasers[l].elevation_deg - base.sensor.lasers[l].elevation_deg), dr.laser_jitter_deg);
  const SimulatorParams none = randomizedParams(base, DomainRandomization::none(), 11);
  EXPECT_EQ(none.sensor.mount_height, base.sensor.mount_height);
  Cloud cloud;
  for (float r : {0.0f, 0.2f, 0.5f, 1.0f}) cloud.push_back(pcl::PointXYZI(1, 0, 0, r));
  Cloud same = cloud;
  randomizeRemission(same, DomainRandomization::none(), 3, 1.0);
  for (std::size_t i = 0; i < cloud.size(); ++i) EXPECT_EQ(same[i].intensity, cloud[i].intensity);
  randomizeRemission(cloud, dr, 3, 1.0);
  EXPECT_EQ(cloud[0].intensity, 0.0f);  // gain and gamma keep 0 at 0
  for (const auto& p : cloud) EXPECT_TRUE(p.intensity >= 0.0f && p.intensity <= 1.0f);
}

TEST(FittedSensor, PerLaserRemissionGainJitterIsOffByDefaultBoundedAndPerLaser) {
  const SimulatorParams base = paramsWith(fittedSensor());
  ASSERT_GE(base.sensor.lasers.size(), 2u);
  const SimulatorParams plain = randomizedParams(base, DomainRandomization{}, 21);
  for (std::size_t l = 0; l < base.sensor.lasers.size(); ++l)
    EXPECT_EQ(plain.sensor.lasers[l].remission_gain, base.sensor.lasers[l].remission_gain);
  DomainRandomization dr;
  dr.laser_remission_gain = 0.3;
  const SimulatorParams a = randomizedParams(base, dr, 21), b = randomizedParams(base, dr, 21),
                        c = randomizedParams(base, dr, 22);
  // The draws come after the ones that existed before: the other perturbations are unchanged.
  EXPECT_EQ(a.sensor.mount_height, plain.sensor.mount_height);
  EXPECT_EQ(a.sensor.lasers.back().elevation_deg, plain.sensor.lasers.back().elevation_deg);
  std::size_t changed = 0, differ_between_scans = 0;
  std::set<double> ratios;
  for (std::size_t l = 0; l < base.sensor.lasers.size(); ++l) {
    const double g0 = base.sensor.lasers[l].remission_gain, ratio = a.sensor.lasers[l].remission_gain / g0;
    EXPECT_EQ(a.sensor.lasers[l].remission_gain, b.sensor.lasers[l].remission_gain);
    EXPECT_GE(ratio, 0.7 - 1e-12);
    EXPECT_LE(ratio, 1.3 + 1e-12);
    changed += ratio != 1.0;
    differ_between_scans += a.sensor.lasers[l].remission_gain != c.sensor.lasers[l].remission_gain;
    ratios.insert(ratio);
  }
  EXPECT_EQ(changed, base.sensor.lasers.size());
  EXPECT_EQ(differ_between_scans, base.sensor.lasers.size());
  EXPECT_EQ(ratios.size(), base.sensor.lasers.size());  // one draw per laser, not one per scan
  for (double bad : {-0.1, 0.95, std::nan("")}) {
    dr.laser_remission_gain = bad;
    EXPECT_THROW(randomizedParams(base, dr, 21), Error) << bad;
  }
}

}  // namespace pcl_smac::sim
