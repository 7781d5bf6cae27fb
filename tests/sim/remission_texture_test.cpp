// Remission texture: stuff surfaces get a slow random field over world space and less
// per-return noise, so neighbouring returns of a road or a facade are alike as on real
// surfaces; the geometry and the things are untouched.
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "pcl_smac/core/class_config.h"
#include "pcl_smac/sim/scan_statistics.h"
#include "pcl_smac/sim/simulator.h"
#include "test_support.h"

namespace pcl_smac::sim {
namespace {

SimulatorParams untextured() {
  SimulatorParams p;
  p.scene.stuff_remission_texture = 0.0;
  p.scene.stuff_remission_speckle = 0.15;
  p.scene.foliage_remission_speckle = 0.15;
  p.scene.grass_remission_speckle = 0.15;
  p.scene.facade_remission_speckle = 0.15;
  p.scene.fence_remission_speckle = 0.15;
  p.scene.bark_remission_speckle = 0.15;
  p.scene.pole_remission_speckle = 0.15;
  p.scene.sidewalk_remission_speckle = 0.15;
  p.scene.parking_remission_speckle = 0.15;
  return p;
}

TEST(StuffRemissionTexture, NeighbouringStuffReturnsAreAlikeAndNothingElseMoves) {
  const ClassConfig config = ClassConfig::loadDefault();
  const SimulatorParams with;
  const SimulatorParams without = untextured();
  RangeImageStatistics stats_with(with.sensor), stats_without(without.sensor);
  std::size_t thing_points = 0;
  for (std::uint64_t seed = 5; seed <= 6; ++seed) {
    const SimulatedScan a = Simulator(with).scan(seed), b = Simulator(without).scan(seed);
    ASSERT_EQ(a.labels, b.labels) << seed;  // the same rays return, from the same surfaces
    ASSERT_EQ(a.cloud.size(), b.cloud.size()) << seed;
    for (std::size_t i = 0; i < a.cloud.size(); ++i) {
      ASSERT_EQ(a.cloud[i].getVector3fMap(), b.cloud[i].getVector3fMap()) << seed << " point " << i;
      if (instanceOf(a.labels[i]) == 0) continue;
      ASSERT_EQ(a.cloud[i].intensity, b.cloud[i].intensity) << seed << " point " << i;  // things keep theirs
      ++thing_points;
    }
    stats_with.add(a.cloud, a.labels, config);
    stats_without.add(b.cloud, b.labels, config);
  }
  EXPECT_GT(thing_points, 1000u);
  const auto cw = stats_with.classNeighbourCorrelation(), co = stats_without.classNeighbourCorrelation();
  for (const std::uint32_t raw : {40u, 48u, 50u}) {  // road, sidewalk, building
    const int t = config.toTrain(raw);
    const std::string name = config.trainName(t);
    ASSERT_TRUE(cw.count(t) && co.count(t)) << name;
    // Without the texture the per-return noise is most of a surface's variation.
    EXPECT_GT(cw.at(t), co.at(t) + 0.1) << name << ": " << cw.at(t) << " against " << co.at(t);
    // The road is smooth; sidewalks carry more speckle (paving; the real ones correlate 0.73).
    if (raw == 40u) {
      EXPECT_GT(cw.at(t), 0.7) << name << ": " << cw.at(t);
    }
    if (raw == 48u) {
      EXPECT_GT(cw.at(t), 0.6) << name << ": " << cw.at(t);
    }
  }
}

TEST(RemissionSpeckle, EachKindOfSurfaceGetsItsOwn) {
  SceneParams p;
  p.stuff_remission_speckle = 0.01;
  p.foliage_remission_speckle = 0.02;
  p.grass_remission_speckle = 0.03;
  p.facade_remission_speckle = 0.04;
  p.fence_remission_speckle = 0.05;
  p.bark_remission_speckle = 0.06;
  p.pole_remission_speckle = 0.07;
  p.sidewalk_remission_speckle = 0.11;
  p.parking_remission_speckle = 0.12;
  p.vehicle_remission_speckle = 0.08;
  p.cycle_remission_speckle = 0.09;
  p.person_remission_speckle = 0.1;
  std::map<std::uint16_t, std::set<float>> stuff, things;  // raw class -> the speckles of its tags
  const auto collect = [&](const TriangleMesh& mesh) {
    for (const SurfaceTag& t : mesh.tags()) (t.instance == 0 ? stuff : things)[t.semantic].insert(t.speckle);
  };
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const Scene scene = generateScene(p, seed);
    collect(scene.static_mesh);
    for (const MovingThing& m : scene.moving) collect(m.mesh);
  }
  const std::map<std::uint16_t, float> expected_stuff = {{40, 0.01f}, {48, 0.11f}, {44, 0.12f}, {70, 0.02f}, {72, 0.03f},
                                                         {50, 0.04f}, {51, 0.05f}, {71, 0.06f}, {80, 0.07f}};
  for (const auto& [raw, speckle] : expected_stuff) {
    ASSERT_TRUE(stuff.count(raw)) << "no stuff of class " << raw << " in six scenes";
    EXPECT_EQ(stuff.at(raw), std::set<float>{speckle}) << "class " << raw;
  }
  // Parked and moving cars, persons standing and walking, riders and their cycles.
  const std::map<std::uint16_t, float> expected_things = {{10, 0.08f}, {252, 0.08f}, {18, 0.08f}, {11, 0.09f},
                                                          {30, 0.1f},  {254, 0.1f},  {31, 0.1f}};
  for (const auto& [raw, speckle] : expected_things) {
    ASSERT_TRUE(things.count(raw)) << "no thing of class " << raw << " in six scenes";
    EXPECT_EQ(things.at(raw), std::set<float>{speckle}) << "class " << raw;
  }
}

TEST(RemissionSpeckle, SidewalksAndParkingTakeTheirOwnWhenSetAndTheRoadsOtherwise) {
  SceneParams p;
  p.stuff_remission_speckle = 0.01;
  p.sidewalk_remission_speckle = -1.0;  // negative: the road's
  p.parking_remission_speckle = -1.0;
  std::map<std::uint16_t, std::set<float>> stuff;
  const auto collect = [&](const SceneParams& params) {
    stuff.clear();
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      const Scene scene = generateScene(params, seed);  // kept: tags() refers into it
      for (const SurfaceTag& t : scene.static_mesh.tags())
        if (t.instance == 0) stuff[t.semantic].insert(t.speckle);
    }
  };
  collect(p);
  ASSERT_TRUE(stuff.count(44) && stuff.count(48));
  EXPECT_EQ(stuff.at(48), std::set<float>{0.01f});
  EXPECT_EQ(stuff.at(44), std::set<float>{0.01f});
  p.sidewalk_remission_speckle = 0.11;
  p.parking_remission_speckle = 0.12;
  collect(p);
  EXPECT_EQ(stuff.at(40), std::set<float>{0.01f});  // the road keeps the ground's
  EXPECT_EQ(stuff.at(48), std::set<float>{0.11f});
  EXPECT_EQ(stuff.at(44), std::set<float>{0.12f});
  p.sidewalk_remission_speckle = 1.5;
  EXPECT_NE(pcl_smac_test::errorOf([&] { generateScene(p, 1); }).find("sidewalk_remission_speckle"), std::string::npos);
  p.sidewalk_remission_speckle = -1.0;
  p.parking_remission_speckle = 1.01;
  EXPECT_NE(pcl_smac_test::errorOf([&] { generateScene(p, 1); }).find("parking_remission_speckle"), std::string::npos);
}

TEST(StuffRemissionTexture, OutOfRangeIsRefused) {
  for (const char* knob : {"stuff_remission_texture", "stuff_remission_texture_scale", "stuff_remission_speckle",
                           "foliage_remission_speckle", "grass_remission_speckle", "facade_remission_speckle",
                           "fence_remission_speckle", "bark_remission_speckle", "pole_remission_speckle",
                           "vehicle_remission_speckle", "cycle_remission_speckle", "person_remission_speckle"}) {
    SceneParams p;
    if (std::string(knob) == "stuff_remission_texture") p.stuff_remission_texture = -0.1;
    if (std::string(knob) == "stuff_remission_texture_scale") p.stuff_remission_texture_scale = 0.0;
    if (std::string(knob) == "stuff_remission_speckle") p.stuff_remission_speckle = 1.5;
    if (std::string(knob) == "foliage_remission_speckle") p.foliage_remission_speckle = -1.0;
    if (std::string(knob) == "grass_remission_speckle") p.grass_remission_speckle = 1.01;
    if (std::string(knob) == "facade_remission_speckle") p.facade_remission_speckle = -0.5;
    if (std::string(knob) == "fence_remission_speckle") p.fence_remission_speckle = 2.0;
    if (std::string(knob) == "bark_remission_speckle") p.bark_remission_speckle = -0.01;
    if (std::string(knob) == "pole_remission_speckle") p.pole_remission_speckle = 1.2;
    if (std::string(knob) == "vehicle_remission_speckle") p.vehicle_remission_speckle = -0.2;
    if (std::string(knob) == "cycle_remission_speckle") p.cycle_remission_speckle = 3.0;
    if (std::string(knob) == "person_remission_speckle") p.person_remission_speckle = -1.0;
    EXPECT_NE(pcl_smac_test::errorOf([&] { generateScene(p, 1); }).find(knob), std::string::npos) << knob;
  }
}

TEST(NeighbourCorrelation, IsPearsonOverThePairs) {
  NeighbourCorrelation same, opposite, none;
  for (int i = 0; i < 10; ++i) {
    same.add(0.1 * i, 0.1 * i + 0.05);
    opposite.add(0.1 * i, 1.0 - 0.1 * i);
  }
  EXPECT_NEAR(same.value(), 1.0, 1e-9);
  EXPECT_NEAR(opposite.value(), -1.0, 1e-9);
  none.add(0.3, 0.4);
  EXPECT_EQ(none.value(), 0.0);  // fewer than two pairs
}

}  // namespace
}  // namespace pcl_smac::sim
