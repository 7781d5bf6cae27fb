// Tests of the simulator's public API: determinism, labels, point counts, sequences,
// threads and parameter checks.
#include <algorithm>
#include <cstring>
#include <map>
#include <set>
#include <thread>

#include <gtest/gtest.h>

#include "pcl_smac/core/error.h"
#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/range/range_projection.h"
#include "pcl_smac/sim/simulator.h"

namespace pcl_smac::sim {
namespace {

bool sameBytes(const SimulatedScan& a, const SimulatedScan& b) {
  if (a.cloud.size() != b.cloud.size() || a.labels != b.labels) return false;
  for (std::size_t i = 0; i < a.cloud.size(); ++i)
    if (std::memcmp(a.cloud[i].data, b.cloud[i].data, 3 * sizeof(float)) != 0 || a.cloud[i].intensity != b.cloud[i].intensity)
      return false;
  return true;
}

const Simulator& defaultSimulator() {
  static const Simulator simulator;
  return simulator;
}

TEST(Simulator, SameSeedGivesSameBytes) {
  const SimulatedScan a = defaultSimulator().scan(11);
  const SimulatedScan b = Simulator().scan(11);
  EXPECT_TRUE(sameBytes(a, b));
  const SimulatedScan c = defaultSimulator().scan(12);
  EXPECT_FALSE(sameBytes(a, c));
}

TEST(Simulator, ScanFromThreadsMatchesSequentialScan) {
  const SimulatedScan expected3 = defaultSimulator().scan(3), expected4 = defaultSimulator().scan(4);
  SimulatedScan got3, got4;
  std::thread t1([&] { got3 = defaultSimulator().scan(3); });
  std::thread t2([&] { got4 = defaultSimulator().scan(4); });
  t1.join();
  t2.join();
  EXPECT_TRUE(sameBytes(expected3, got3));
  EXPECT_TRUE(sameBytes(expected4, got4));
}

TEST(Simulator, Hdl64PointCountLikeSemanticKitti) {
  // Real HDL-64E SemanticKITTI scans have about 120-125k points: the median of a few scans
  // must fall there, and no scan far outside.
  std::vector<std::size_t> counts;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const SimulatedScan scan = defaultSimulator().scan(seed);
    EXPECT_GE(scan.cloud.size(), 115000u) << "seed " << seed;
    EXPECT_LE(scan.cloud.size(), 131072u) << "seed " << seed;
    EXPECT_EQ(scan.cloud.size(), scan.labels.size());
    EXPECT_EQ(scan.cloud.width, scan.cloud.size());
    EXPECT_EQ(scan.cloud.height, 1u);
    counts.push_back(scan.cloud.size());
  }
  std::sort(counts.begin(), counts.end());
  const std::size_t median = (counts[3] + counts[4]) / 2;
  EXPECT_GE(median, 120000u);
  EXPECT_LE(median, 125000u);
}

TEST(Simulator, PointsAreInTheKittiSensorFrame) {
  const SensorParams hdl = SensorParams::hdl64();
  const SimulatedScan scan = defaultSimulator().scan(5);
  std::vector<float> road_z;
  for (std::size_t i = 0; i < scan.cloud.size(); ++i) {
    const auto& p = scan.cloud[i];
    const double r = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
    ASSERT_GE(r, hdl.min_range - 1e-3);
    ASSERT_LE(r, hdl.max_range + 1e-3);
    ASSERT_GE(p.intensity, 0.0f);
    ASSERT_LE(p.intensity, 1.0f);
    if (semanticOf(scan.labels[i]) == 40 && r < 20) road_z.push_back(p.z);
  }
  ASSERT_GT(road_z.size(), 1000u);
  std::nth_element(road_z.begin(), road_z.begin() + road_z.size() / 2, road_z.end());
  EXPECT_NEAR(road_z[road_z.size() / 2], -hdl.mount_height, 0.05);
}

TEST(Simulator, LabelsAreKnownAndInstancesAreUniquePerThing) {
  const ClassConfig config = ClassConfig::loadDefault();
  for (std::uint64_t seed : {21, 22}) {
    const SimulatedScan scan = defaultSimulator().scan(seed);
    std::map<std::uint32_t, std::uint32_t> class_of_instance;
    std::size_t thing_points = 0;
    for (std::uint32_t label : scan.labels) {
      const std::uint32_t raw = semanticOf(label), inst = instanceOf(label);
      ASSERT_TRUE(config.knowsRaw(raw)) << raw;
      const int train = config.toTrain(raw);
      if (config.isThing(train)) {
        ASSERT_GT(inst, 0u) << "thing point without instance, class " << raw;
        const auto it = class_of_instance.emplace(inst, raw).first;
        ASSERT_EQ(it->second, raw) << "instance " << inst << " spans two classes";
        ++thing_points;
      } else {
        ASSERT_EQ(inst, 0u) << "stuff point with instance, class " << raw;
      }
    }
    EXPECT_GT(class_of_instance.size(), 5u);
    EXPECT_GT(thing_points, 300u);
  }
}

TEST(Simulator, EveryTrainClassAppearsAcrossAFewScans) {
  const ClassConfig config = ClassConfig::loadDefault();
  std::set<int> seen;
  for (std::uint64_t seed = 100; seed < 116; ++seed)
    for (std::uint32_t label : defaultSimulator().scan(seed).labels) seen.insert(config.toTrain(semanticOf(label)));
  for (int t = 1; t < config.numClasses(); ++t) EXPECT_TRUE(seen.count(t)) << "missing " << config.trainName(t);
}

TEST(Simulator, ScansProjectOntoTheHdl64RangeImage) {
  const SimulatedScan scan = defaultSimulator().scan(8);
  const RangeProjection projection(SensorParams::hdl64());
  const RangeImage image = projection.project(scan.cloud);
  std::size_t occupied = 0;
  for (auto p : image.pixel_point) occupied += p >= 0;
  EXPECT_EQ(image.skipped_points, 0u);
  EXPECT_LT(image.out_of_fov_points, scan.cloud.size() / 100);
  EXPECT_GT(occupied, scan.cloud.size() * 8 / 10);
}

TEST(Simulator, SequenceFollowsTheEgoThroughOneScene) {
  SimulatorParams params;
  params.ego_speed_min = params.ego_speed_max = 10.0;
  const Simulator simulator(params);
  const auto scans = simulator.sequence(33, 3);
  ASSERT_EQ(scans.size(), 3u);
  const auto poses = simulator.sequencePoses(33, 3);
  ASSERT_EQ(poses.size(), 3u);
  EXPECT_NEAR((poses[2].block<3, 1>(0, 3) - poses[0].block<3, 1>(0, 3)).norm(), 2.0, 0.05);
  // Things keep their labels (class and instance id) from frame to frame.
  std::set<std::uint32_t> first, last;
  for (auto l : scans[0].labels) if (instanceOf(l) > 0) first.insert(l);
  for (auto l : scans[2].labels) if (instanceOf(l) > 0) last.insert(l);
  ASSERT_GT(first.size(), 5u);
  std::vector<std::uint32_t> common;
  std::set_intersection(first.begin(), first.end(), last.begin(), last.end(), std::back_inserter(common));
  EXPECT_GT(common.size(), first.size() / 2);
  EXPECT_FALSE(sameBytes(scans[0], scans[1]));
  // One scan alone equals the same scan of the whole sequence.
  EXPECT_TRUE(sameBytes(simulator.sequenceScan(33, 3, 1), scans[1]));
}

TEST(Simulator, RollingShutterDistortsAMovingScan) {
  SimulatorParams params;
  params.ego_speed_min = params.ego_speed_max = 12.0;
  const SimulatedScan still = Simulator(params).sequenceScan(41, 2, 0);
  params.rolling_shutter = true;
  const SimulatedScan rolling = Simulator(params).sequenceScan(41, 2, 0);
  EXPECT_FALSE(sameBytes(still, rolling));
  // Still close: the ego moves 1.2 m during the sweep.
  EXPECT_NEAR(static_cast<double>(rolling.cloud.size()), static_cast<double>(still.cloud.size()), 0.05 * still.cloud.size());
}

TEST(Simulator, OtherSensorsWork) {
  for (const char* name : {"vlp16", "hdl32", "os1-128"}) {
    SimulatorParams params;
    params.sensor = SensorParams::preset(name);
    const SimulatedScan scan = Simulator(params).scan(2);
    const std::size_t rays = static_cast<std::size_t>(params.sensor.height) * params.sensor.width;
    EXPECT_GT(scan.cloud.size(), rays / 3) << name;
    EXPECT_LE(scan.cloud.size(), rays) << name;
  }
}

TEST(Simulator, BadParametersAreRejected) {
  SimulatorParams p;
  p.scene.crowdedness = 1.5;
  EXPECT_THROW(Simulator{p}, Error);
  p = SimulatorParams();
  p.scene.thing_density = -1;
  EXPECT_THROW(Simulator{p}, Error);
  p = SimulatorParams();
  p.sensor.width = 0;
  EXPECT_THROW(Simulator{p}, Error);
  p = SimulatorParams();
  p.scan_period = 0;
  EXPECT_THROW(Simulator{p}, Error);
  p = SimulatorParams();
  p.ego_speed_min = 5;
  p.ego_speed_max = 1;
  EXPECT_THROW(Simulator{p}, Error);
  EXPECT_THROW(defaultSimulator().sequence(1, 0), Error);
  EXPECT_THROW(defaultSimulator().sequenceScan(1, 3, 3), Error);
  try {
    p = SimulatorParams();
    p.scene.crowdedness = 1.5;
    Simulator s(p);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("crowdedness"), std::string::npos);
  }
}

TEST(Simulator, ThingDensityZeroGivesNoThings) {
  SimulatorParams p;
  p.scene.thing_density = 0.0;
  const ClassConfig config = ClassConfig::loadDefault();
  for (std::uint64_t seed : {9, 10, 11})
    for (auto l : Simulator(p).scan(seed).labels) ASSERT_FALSE(config.isThing(config.toTrain(semanticOf(l)))) << semanticOf(l);
}

}  // namespace
}  // namespace pcl_smac::sim
