#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "pcl_smac/core/error.h"
#include "pcl_smac/core/bev/sma.h"

using namespace pcl_smac;

namespace {

// Brute force: the window of each direction by scanning every cell of the grid.
bool inWindow(const BevCellCoord& u, const BevCellCoord& v, int d, int k) {
  const int di = v.x - u.x, dj = v.y - u.y, h = k / 2;
  switch (d) {
    case kSmaWest: return di == 0 && dj <= 0 && dj >= -k;
    case kSmaEast: return di == 0 && dj >= 0 && dj <= k;
    case kSmaNorth: return dj == 0 && di <= 0 && di >= -k;
    case kSmaSouth: return dj == 0 && di >= 0 && di <= k;
    default: return std::abs(di) <= h && std::abs(dj) <= h;
  }
}

std::vector<float> bruteCentres(const BevGrid& g, int k) {
  std::vector<float> out(g.cellCount() * 10);
  for (std::size_t c = 0; c < g.cellCount(); ++c)
    for (int d = 0; d < 5; ++d) {
      double sx = 0, sy = 0;
      int n = 0;
      for (std::size_t o = 0; o < g.cellCount(); ++o)
        if (inWindow(g.coord(c), g.coord(o), d, k)) {
          sx += g.meanX(o);
          sy += g.meanY(o);
          ++n;
        }
      out[(c * 5 + d) * 2] = static_cast<float>(sx / n);
      out[(c * 5 + d) * 2 + 1] = static_cast<float>(sy / n);
    }
  return out;
}

BevGrid randomGrid(unsigned seed, std::size_t n, float extent) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-extent, extent);
  std::vector<float> xy(2 * n);
  for (auto& v : xy) v = u(rng);
  return BevGrid(xy, 0.5f);
}

}  // namespace

TEST(Sma, HandComputedCross) {
  //  y=1:  .  A  .
  //  y=0:  B  C  D      (cells at x = -1, 0, 1; one point at each cell centre)
  //  y=-1: .  E  .
  const std::vector<float> xy{0.25f, 0.75f, -0.25f, 0.25f, 0.25f, 0.25f, 0.75f, 0.25f, 0.25f, -0.25f};
  const BevGrid g(xy, 0.5f);
  const std::vector<float> c = smaCentres(g, 3);
  const std::size_t C = static_cast<std::size_t>(g.pointCell(2));  // the middle cell
  auto at = [&](int d, int axis) { return c[(C * 5 + d) * 2 + axis]; };
  EXPECT_FLOAT_EQ(at(kSmaWest, 0), 0.25f);  // (C + E) / 2: W runs along -y
  EXPECT_FLOAT_EQ(at(kSmaWest, 1), 0.0f);
  EXPECT_FLOAT_EQ(at(kSmaEast, 1), 0.5f);   // (C + A) / 2
  EXPECT_FLOAT_EQ(at(kSmaNorth, 0), 0.0f);  // (C + B) / 2: N runs along -x
  EXPECT_FLOAT_EQ(at(kSmaNorth, 1), 0.25f);
  EXPECT_FLOAT_EQ(at(kSmaSouth, 0), 0.5f);  // (C + D) / 2
  EXPECT_FLOAT_EQ(at(kSmaCentre, 0), 0.25f); // all five
  EXPECT_FLOAT_EQ(at(kSmaCentre, 1), 0.25f);
  // With K = 1 the centre window is the cell alone.
  const std::vector<float> c1 = smaCentres(g, 1);
  EXPECT_FLOAT_EQ(c1[(C * 5 + kSmaCentre) * 2], 0.25f);
  EXPECT_FLOAT_EQ(c1[(C * 5 + kSmaCentre) * 2 + 1], 0.25f);
  EXPECT_FLOAT_EQ(c1[(C * 5 + kSmaWest) * 2 + 1], 0.0f);
}

TEST(Sma, CentresMatchBruteForceOnRandomGrids) {
  for (unsigned seed = 1; seed <= 6; ++seed)
    for (int k : {1, 2, 3, 5, 7}) {
      const BevGrid g = randomGrid(seed, 400, 4.0f + seed);
      const std::vector<float> fast = smaCentres(g, k), ref = bruteCentres(g, k);
      ASSERT_EQ(fast.size(), ref.size());
      for (std::size_t i = 0; i < fast.size(); ++i) ASSERT_NEAR(fast[i], ref[i], 1e-4) << "seed " << seed << " k " << k;
    }
}

TEST(SmaWindowSpec, OffsetsFillTheirBoxesAndFollowThePaper) {
  const BevCellCoord origin;
  for (int k : {1, 2, 3, 7}) {
    for (int d = 0; d < kSmaDirections; ++d) {
      const SmaWindowBox box = smaWindowBox(d, k);
      const std::vector<SmaOffset> offsets = smaWindowOffsets(d, k);
      ASSERT_EQ(offsets.size(), static_cast<std::size_t>((box.dx_max - box.dx_min + 1) * (box.dy_max - box.dy_min + 1)))
          << "direction " << d << " K " << k;
      EXPECT_EQ(offsets.front(), (SmaOffset{d == kSmaCentre ? box.dx_min : 0, d == kSmaCentre ? box.dy_min : 0}));
      std::set<std::pair<int, int>> seen;
      for (const SmaOffset& o : offsets) {
        EXPECT_TRUE(inWindow(origin, BevCellCoord{o.dx, o.dy}, d, k)) << "direction " << d << " K " << k;
        EXPECT_GE(o.dx, box.dx_min);
        EXPECT_LE(o.dx, box.dx_max);
        EXPECT_GE(o.dy, box.dy_min);
        EXPECT_LE(o.dy, box.dy_max);
        seen.insert({o.dx, o.dy});
      }
      EXPECT_EQ(seen.size(), offsets.size());  // no offset twice
      EXPECT_EQ(seen.count({0, 0}), 1u);       // the cell itself is in every window
    }
    // The arms run from the cell outward, K + 1 cells each; C is the (K/2)-square.
    EXPECT_EQ(smaWindowOffsets(kSmaWest, k).back(), (SmaOffset{0, -k}));
    EXPECT_EQ(smaWindowOffsets(kSmaEast, k).back(), (SmaOffset{0, k}));
    EXPECT_EQ(smaWindowOffsets(kSmaNorth, k).back(), (SmaOffset{-k, 0}));
    EXPECT_EQ(smaWindowOffsets(kSmaSouth, k).back(), (SmaOffset{k, 0}));
    EXPECT_EQ(smaWindowOffsets(kSmaWest, k).size(), static_cast<std::size_t>(k + 1));
    EXPECT_EQ(smaWindowOffsets(kSmaCentre, k).size(), static_cast<std::size_t>((k / 2 * 2 + 1) * (k / 2 * 2 + 1)));
  }
  EXPECT_THROW(smaWindowBox(kSmaWest, 0), Error);
  EXPECT_THROW(smaWindowBox(kSmaDirections, 7), Error);
}

TEST(Sma, WindowsMatchBruteForce) {
  const BevGrid g = randomGrid(11, 300, 4.0f);
  const int k = 7;
  const SmaWindows w = smaWindows(g, k);
  ASSERT_EQ(w.begin.size(), g.cellCount() * 5 + 1);
  for (std::size_t c = 0; c < g.cellCount(); ++c)
    for (int d = 0; d < 5; ++d) {
      std::set<std::uint32_t> got(w.cells.begin() + w.begin[c * 5 + d], w.cells.begin() + w.begin[c * 5 + d + 1]);
      std::set<std::uint32_t> want;
      for (std::size_t o = 0; o < g.cellCount(); ++o)
        if (inWindow(g.coord(c), g.coord(o), d, k)) want.insert(static_cast<std::uint32_t>(o));
      ASSERT_EQ(got, want) << "cell " << c << " direction " << d;
      EXPECT_EQ(w.begin[c * 5 + d + 1] - w.begin[c * 5 + d], want.size());  // no duplicates
    }
}

TEST(Sma, AttentionIsASoftmaxMixture) {
  const std::vector<float> centres{0, 0, 1, 0, 0, 1, 0, -1, 2, 2};  // one cell, five centres
  // Equal weights without logits.
  auto eq = smaAttend(centres, {}, 1);
  EXPECT_FLOAT_EQ(eq[0], 3.0f / 5);
  EXPECT_FLOAT_EQ(eq[1], 2.0f / 5);
  // A dominant logit selects its centre; shifting all logits changes nothing.
  auto east = smaAttend(centres, {0, 50, 0, 0, 0}, 1);
  EXPECT_NEAR(east[0], 1.0f, 1e-6);
  EXPECT_NEAR(east[1], 0.0f, 1e-6);
  const std::vector<float> l{0.3f, -1.0f, 2.0f, 0.5f, 1.0f};
  std::vector<float> l2 = l;
  for (auto& v : l2) v += 100.0f;
  const auto a = smaAttend(centres, l, 1), b = smaAttend(centres, l2, 1);
  EXPECT_NEAR(a[0], b[0], 1e-5);
  EXPECT_NEAR(a[1], b[1], 1e-5);
  double z = 0, x = 0;
  for (int d = 0; d < 5; ++d) z += std::exp(l[d]);
  for (int d = 0; d < 5; ++d) x += std::exp(l[d]) / z * centres[2 * d];
  EXPECT_NEAR(a[0], x, 1e-5);
}

TEST(Sma, KernelPerCellTakesEachCellFromItsOwnKernel) {
  const BevGrid g = randomGrid(5, 300, 4.0f);
  const std::size_t n = g.cellCount();
  std::mt19937 rng(9);
  std::normal_distribution<float> z(0.0f, 2.0f);
  std::vector<float> logits(n * 5);
  for (auto& v : logits) v = z(rng);
  std::vector<int> kernels(n);
  for (std::size_t c = 0; c < n; ++c) kernels[c] = std::vector<int>{0, 3, 7}[c % 3];
  const std::vector<float> mixed = sparseMultiDirectionalAttention(g, logits, kernels);
  const std::vector<float> k3 = sparseMultiDirectionalAttention(g, logits, SmaParams{3, 0.5});
  const std::vector<float> k7 = sparseMultiDirectionalAttention(g, logits, SmaParams{7, 0.5});
  ASSERT_EQ(mixed.size(), 2 * n);
  std::size_t moved = 0;
  for (std::size_t c = 0; c < n; ++c)
    for (int a = 0; a < 2; ++a) {
      const float want = kernels[c] == 0 ? g.meanPositions()[2 * c + a] : (kernels[c] == 3 ? k3 : k7)[2 * c + a];
      EXPECT_EQ(mixed[2 * c + a], want) << "cell " << c << " K " << kernels[c];
      if (kernels[c] == 7 && k7[2 * c + a] != k3[2 * c + a]) ++moved;
    }
  EXPECT_GT(moved, n / 10);  // the two kernels differ, so the check above can tell them apart
  // One K for every cell is the single-kernel call.
  EXPECT_EQ(sparseMultiDirectionalAttention(g, logits, std::vector<int>(n, 7)), k7);
  EXPECT_THROW(sparseMultiDirectionalAttention(g, logits, std::vector<int>(n - 1, 7)), Error);
  EXPECT_THROW(sparseMultiDirectionalAttention(g, logits, std::vector<int>(n, -1)), Error);
}

TEST(Sma, BadArgumentsThrow) {
  const BevGrid g(std::vector<float>{0, 0}, 0.5f);
  EXPECT_THROW(smaCentres(g, 0), Error);
  EXPECT_THROW(smaAttend(std::vector<float>(10), std::vector<float>(4), 1), Error);
  EXPECT_THROW(sparseMultiDirectionalAttention(g, std::vector<float>(3)), Error);
}
