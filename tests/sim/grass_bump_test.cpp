// Grass bumps: terrain returns come back from a smooth height field over the ground, so a
// return moves along its own ray, up or down by the field where it hit, neighbours alike.
#include <cmath>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "pcl_smac/core/class_config.h"
#include "pcl_smac/sim/simulator.h"
#include "test_support.h"

namespace pcl_smac::sim {
namespace {

constexpr std::uint16_t kTerrainRaw = 72;

struct Lift {
  float x, y, dz;
};

// The height change of each near terrain return (within 12 m, where the ground is gently
// sloped), with the field against the scan without it; every other point must stay put.
std::vector<Lift> terrainLifts(double height, double scale) {
  SimulatorParams with, without;
  with.scene.grass_bump_height = height;
  with.scene.grass_bump_scale = scale;
  without.scene.grass_bump_height = 0.0;
  std::vector<Lift> lifts;
  for (std::uint64_t seed = 3; seed <= 4; ++seed) {
    const SimulatedScan a = Simulator(with).scan(seed), b = Simulator(without).scan(seed);
    EXPECT_EQ(a.labels, b.labels) << seed;  // the same rays return, from the same surfaces
    if (a.cloud.size() != b.cloud.size()) return {};
    for (std::size_t i = 0; i < a.cloud.size(); ++i) {
      const Eigen::Vector3f p = a.cloud[i].getVector3fMap(), q = b.cloud[i].getVector3fMap();
      if (semanticOf(a.labels[i]) != kTerrainRaw) {
        EXPECT_EQ(p, q) << seed << " point " << i;
        continue;
      }
      EXPECT_NEAR(p.normalized().dot(q.normalized()), 1.0f, 1e-5f);  // along the same ray
      if (q.head<2>().norm() < 12.0f) lifts.push_back({q.x(), q.y(), p.z() - q.z()});
    }
  }
  return lifts;
}

double correlation(const std::vector<std::pair<float, float>>& pairs) {
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  for (const auto& [a, b] : pairs) {
    sa += a, sb += b, saa += a * a, sbb += b * b, sab += a * b;
  }
  const double n = static_cast<double>(pairs.size());
  const double cov = sab / n - sa / n * sb / n;
  return cov / std::sqrt((saa / n - sa / n * sa / n) * (sbb / n - sb / n * sb / n));
}

TEST(GrassBumps, TerrainMovesUpAndDownByASmoothFieldAndNothingElseMoves) {
  const std::vector<Lift> lifts = terrainLifts(0.05, 1.0);
  ASSERT_GT(lifts.size(), 500u);
  double sum = 0.0, sum2 = 0.0;
  std::size_t up = 0, down = 0;
  for (const Lift& l : lifts) {
    sum += l.dz, sum2 += l.dz * l.dz;
    up += l.dz > 1e-3f, down += l.dz < -1e-3f;
  }
  const double n = static_cast<double>(lifts.size());
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.05, 0.025);  // the field's standard deviation
  EXPECT_GT(up, lifts.size() / 5);                // raised and lowered, not one way
  EXPECT_GT(down, lifts.size() / 5);
  // Returns within a 0.2 m cell are lifted alike; returns far apart are not.
  std::map<std::pair<int, int>, std::vector<float>> cells;
  for (const Lift& l : lifts)
    cells[{static_cast<int>(std::floor(l.x / 0.2f)), static_cast<int>(std::floor(l.y / 0.2f))}].push_back(l.dz);
  std::vector<std::pair<float, float>> near, far;
  for (const auto& [cell, dz] : cells)
    for (std::size_t i = 1; i < dz.size(); ++i) near.emplace_back(dz[0], dz[i]);
  for (std::size_t i = 0; i + lifts.size() / 2 < lifts.size(); ++i) {
    const Lift &a = lifts[i], &b = lifts[i + lifts.size() / 2];
    if (std::hypot(a.x - b.x, a.y - b.y) > 5.0f) far.emplace_back(a.dz, b.dz);
  }
  ASSERT_GT(near.size(), 100u);
  ASSERT_GT(far.size(), 100u);
  EXPECT_GT(correlation(near), 0.8);
  EXPECT_LT(std::abs(correlation(far)), 0.3);
}

TEST(GrassBumps, OutOfRangeIsRefusedByName) {
  SceneParams p;
  p.grass_bump_height = 0.3;
  EXPECT_NE(pcl_smac_test::errorOf([&] { generateScene(p, 1); }).find("grass_bump_height"), std::string::npos);
  p = SceneParams();
  p.grass_bump_scale = 0.01;
  EXPECT_NE(pcl_smac_test::errorOf([&] { generateScene(p, 1); }).find("grass_bump_scale"), std::string::npos);
}

}  // namespace
}  // namespace pcl_smac::sim
