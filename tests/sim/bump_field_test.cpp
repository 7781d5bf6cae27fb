// Bump fields: returns from grass and from facades come back from a smooth field of bumps over
// the surface, so a return moves along its own ray, nearer or farther by the field where it
// hit, neighbours alike, and no other point moves.
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <tuple>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "pcl_smac/core/class_config.h"
#include "pcl_smac/sim/simulator.h"
#include "test_support.h"

namespace pcl_smac::sim {
namespace {

constexpr std::uint16_t kBuildingRaw = 50, kTerrainRaw = 72;

struct Move {
  Eigen::Vector3f at;  ///< where the return was without the field
  float along;         ///< how much nearer it came (metres along the ray; negative: farther)
  float dz;            ///< its height change
};

// The moves of the returns of `semantic` within 12 m (horizontally), with the field set by
// `configure` against the scan without any bump field; every other point must stay put.
std::vector<Move> movesOf(std::uint16_t semantic, const std::function<void(SceneParams&)>& configure) {
  SimulatorParams with, without;
  without.scene.grass_bump_height = 0.0;
  without.scene.facade_bump_height = 0.0;
  with.scene = without.scene;
  configure(with.scene);
  std::vector<Move> moves;
  for (std::uint64_t seed = 3; seed <= 4; ++seed) {
    const SimulatedScan a = Simulator(with).scan(seed), b = Simulator(without).scan(seed);
    EXPECT_EQ(a.labels, b.labels) << seed;  // the same rays return, from the same surfaces
    if (a.cloud.size() != b.cloud.size()) return {};
    for (std::size_t i = 0; i < a.cloud.size(); ++i) {
      const Eigen::Vector3f p = a.cloud[i].getVector3fMap(), q = b.cloud[i].getVector3fMap();
      if (semanticOf(a.labels[i]) != semantic) {
        EXPECT_EQ(p, q) << seed << " point " << i;
        continue;
      }
      EXPECT_NEAR(p.normalized().dot(q.normalized()), 1.0f, 1e-5f);  // along the same ray
      if (q.head<2>().norm() < 12.0f) moves.push_back({q, q.norm() - p.norm(), p.z() - q.z()});
    }
  }
  return moves;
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

using MoveValue = std::function<float(const Move&)>;

double rms(const std::vector<Move>& moves, const MoveValue& value) {
  double sum2 = 0.0;
  for (const Move& m : moves) sum2 += static_cast<double>(value(m)) * value(m);
  return moves.empty() ? 0.0 : std::sqrt(sum2 / static_cast<double>(moves.size()));
}

// `value` of moves within a cell of `cell` metres alike (correlation > 0.8), of moves more
// than 5 m apart not (|correlation| < 0.3); both ways (at least a fifth each way).
void expectSmoothBothWays(const std::vector<Move>& moves, float cell, const MoveValue& value) {
  ASSERT_GT(moves.size(), 500u);
  std::size_t up = 0, down = 0;
  for (const Move& m : moves) up += value(m) > 1e-3f, down += value(m) < -1e-3f;
  EXPECT_GT(up, moves.size() / 5);
  EXPECT_GT(down, moves.size() / 5);
  std::map<std::tuple<int, int, int>, std::vector<float>> cells;
  for (const Move& m : moves) {
    const Eigen::Vector3f c = m.at / cell;
    cells[{static_cast<int>(std::floor(c.x())), static_cast<int>(std::floor(c.y())), static_cast<int>(std::floor(c.z()))}]
        .push_back(value(m));
  }
  std::vector<std::pair<float, float>> near, far;
  for (const auto& [key, v] : cells)
    for (std::size_t i = 1; i < v.size(); ++i) near.emplace_back(v[0], v[i]);
  for (std::size_t i = 0; i + moves.size() / 2 < moves.size(); ++i) {
    const Move &a = moves[i], &b = moves[i + moves.size() / 2];
    if ((a.at - b.at).norm() > 5.0f) far.emplace_back(value(a), value(b));
  }
  ASSERT_GT(near.size(), 100u);
  ASSERT_GT(far.size(), 100u);
  EXPECT_GT(correlation(near), 0.8);
  EXPECT_LT(std::abs(correlation(far)), 0.3);
}

TEST(BumpFields, TerrainMovesUpAndDownByASmoothHeightField) {
  const std::vector<Move> lifts = movesOf(kTerrainRaw, [](SceneParams& p) {
    p.grass_bump_height = 0.05;
    p.grass_bump_scale = 1.0;
  });
  const MoveValue dz = [](const Move& m) { return m.dz; };
  // On gently sloping ground near the sensor the height change is the field's value.
  EXPECT_NEAR(rms(lifts, dz), 0.05, 0.025);
  expectSmoothBothWays(lifts, 0.2f, dz);
}

TEST(BumpFields, FacadesMoveInAndOutByASmoothField) {
  const std::vector<Move> moves = movesOf(kBuildingRaw, [](SceneParams& p) {
    p.facade_bump_height = 0.03;
    p.facade_bump_scale = 0.5;
  });
  const MoveValue along = [](const Move& m) { return m.along; };
  // Along the ray, the offset over the incidence cosine: at least the field's own size.
  EXPECT_GT(rms(moves, along), 0.02);
  expectSmoothBothWays(moves, 0.1f, along);
}

TEST(BumpFields, OutOfRangeIsRefusedByName) {
  const auto refused = [](const std::function<void(SceneParams&)>& set, const std::string& name) {
    SceneParams p;
    set(p);
    EXPECT_NE(pcl_smac_test::errorOf([&] { generateScene(p, 1); }).find(name), std::string::npos) << name;
  };
  refused([](SceneParams& p) { p.grass_bump_height = 0.3; }, "grass_bump_height");
  refused([](SceneParams& p) { p.grass_bump_scale = 0.01; }, "grass_bump_scale");
  refused([](SceneParams& p) { p.facade_bump_height = -0.01; }, "facade_bump_height");
  refused([](SceneParams& p) { p.facade_bump_scale = 20.0; }, "facade_bump_scale");
}

}  // namespace
}  // namespace pcl_smac::sim
