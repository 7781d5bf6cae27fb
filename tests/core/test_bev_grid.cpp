#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <random>

#include "pcl_smac/core/bev/bev_grid.h"
#include "pcl_smac/core/error.h"

using pcl_smac::BevGrid;

TEST(BevGrid, CellsMeansAndMembers) {
  // Cell size 0.5: items 0 and 2 share cell (0, 0); item 1 is in (-1, 2); item 3 in (3, 0).
  const std::vector<float> xy{0.1f, 0.2f, -0.1f, 1.2f, 0.3f, 0.4f, 1.6f, 0.0f};
  const std::vector<float> feat{1, 10, 2, 20, 3, 30, 4, 40};
  const BevGrid g(xy, 0.5f, feat, 2);
  ASSERT_EQ(g.cellCount(), 3u);
  // Ascending (y, x): (0,0), (3,0), (-1,2).
  EXPECT_EQ(g.coord(0).x, 0);
  EXPECT_EQ(g.coord(0).y, 0);
  EXPECT_EQ(g.coord(1).x, 3);
  EXPECT_EQ(g.coord(2).x, -1);
  EXPECT_EQ(g.coord(2).y, 2);
  EXPECT_FLOAT_EQ(g.meanX(0), 0.2f);
  EXPECT_FLOAT_EQ(g.meanY(0), 0.3f);
  EXPECT_FLOAT_EQ(g.meanFeatures(0)[0], 2.0f);
  EXPECT_FLOAT_EQ(g.meanFeatures(0)[1], 20.0f);
  ASSERT_EQ(g.memberCount(0), 2u);
  EXPECT_EQ(g.members(0)[0], 0u);
  EXPECT_EQ(g.members(0)[1], 2u);
  EXPECT_EQ(g.pointCell(1), 2);
  EXPECT_EQ(g.pointCell(3), 1);
  EXPECT_EQ(g.findCell(3, 0), 1);
  EXPECT_EQ(g.findCell(1, 0), -1);
  EXPECT_EQ(g.findCell(-1, 2), 2);
}

TEST(BevGrid, FloorForNegativeCoordinates) {
  const BevGrid g(std::vector<float>{-0.01f, -0.49f, -0.5f, -0.51f}, 0.5f);
  ASSERT_EQ(g.cellCount(), 2u);
  EXPECT_EQ(g.coord(g.pointCell(0)).x, -1);
  EXPECT_EQ(g.coord(g.pointCell(0)).y, -1);
  EXPECT_EQ(g.coord(g.pointCell(1)).x, -1);
  EXPECT_EQ(g.coord(g.pointCell(1)).y, -2);
}

TEST(BevGrid, NonFiniteItemsAreNotGridded) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const BevGrid g(std::vector<float>{nan, 0.0f, 1.0f, 1.0f}, 0.5f);
  EXPECT_EQ(g.cellCount(), 1u);
  EXPECT_EQ(g.pointCell(0), -1);
  EXPECT_EQ(g.pointCell(1), 0);
  const auto items = g.toItems(std::vector<int>{7}, -3);
  EXPECT_EQ(items, (std::vector<int>{-3, 7}));
}

TEST(BevGrid, EmptyInput) {
  const BevGrid g(std::vector<float>{}, 0.5f);
  EXPECT_EQ(g.cellCount(), 0u);
  EXPECT_EQ(g.findCell(0, 0), -1);
}

TEST(BevGrid, BadInputThrows) {
  EXPECT_THROW(BevGrid(std::vector<float>{0, 0}, 0.0f), pcl_smac::Error);
  EXPECT_THROW(BevGrid(std::vector<float>{0, 0, 1}, 0.5f), pcl_smac::Error);
  EXPECT_THROW(BevGrid(std::vector<float>{0, 0}, 0.5f, std::vector<float>{1, 2, 3}, 2), pcl_smac::Error);
  EXPECT_THROW(BevGrid(std::vector<float>{1e12f, 0}, 1e-3f), pcl_smac::Error);
}

TEST(BevGrid, MatchesAMapOnRandomPoints) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-20.0f, 20.0f);
  std::vector<float> xy(2 * 3000);
  for (auto& v : xy) v = u(rng);
  const BevGrid g(xy, 0.5f);
  std::map<std::pair<int, int>, std::vector<std::size_t>> ref;
  for (std::size_t i = 0; i < 3000; ++i)
    ref[{static_cast<int>(std::floor(xy[2 * i + 1] / 0.5f)), static_cast<int>(std::floor(xy[2 * i] / 0.5f))}].push_back(i);
  ASSERT_EQ(g.cellCount(), ref.size());
  std::size_t c = 0;
  for (const auto& [key, members] : ref) {
    EXPECT_EQ(g.coord(c).y, key.first);
    EXPECT_EQ(g.coord(c).x, key.second);
    ASSERT_EQ(g.memberCount(c), members.size());
    double sx = 0;
    for (std::size_t k = 0; k < members.size(); ++k) {
      EXPECT_EQ(g.members(c)[k], members[k]);
      sx += xy[2 * members[k]];
    }
    EXPECT_NEAR(g.meanX(c), sx / members.size(), 1e-5);
    ++c;
  }
}
