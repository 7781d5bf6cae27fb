// Differentiable SMA against a brute-force computation on a tiny grid, and against the
// core's plain C++ SMA (inference must see the neighbourhoods training saw).
#include <array>
#include <cmath>
#include <map>
#include <random>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "pcl_smac/core/bev/bev_grid.h"
#include "pcl_smac/core/bev/sma.h"
#include "pcl_smac/net/sma_torch.h"

using namespace pcl_smac::net;
using pcl_smac::SmaParams;

namespace {
torch::Tensor randomPoints(int n, unsigned seed, float extent) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-extent, extent);
  auto t = torch::empty({n, 2});
  for (int i = 0; i < n; ++i) t[i][0] = u(rng), t[i][1] = u(rng);
  return t;
}
}  // namespace

namespace {
// Window membership straight from the paper's definitions (eq. 4), independent of
// sma_windows.h: W / E walk the second cell index down / up by 0..K, N / S the first one,
// C is the (K/2)-square around the cell.
bool inWindow(int d, int dix, int diy, int K) {
  switch (d) {
    case 0: return dix == 0 && diy >= -K && diy <= 0;
    case 1: return dix == 0 && diy >= 0 && diy <= K;
    case 2: return diy == 0 && dix >= -K && dix <= 0;
    case 3: return diy == 0 && dix >= 0 && dix <= K;
    default: return std::abs(dix) <= K / 2 && std::abs(diy) <= K / 2;
  }
}
}  // namespace

TEST(SmaTorch, HandComputedTinyGrid) {
  // Cell 0.5 m, K = 3. Cells: A (0,0) with two points (mean (0.2, 0.2)); B (0,2) one point
  // (0.2, 1.2); C (3,0) one point (1.6, 0.2).
  const auto pts = torch::tensor({0.1f, 0.1f, 0.3f, 0.3f, 0.2f, 1.2f, 1.6f, 0.2f}).reshape({4, 2});
  const BevCells cells = buildBevCells(pts, std::vector<int32_t>(4, 0), SmaParams{3, 0.5});
  ASSERT_EQ(cells.count, 3);
  EXPECT_EQ(cells.point_cell[0], cells.point_cell[1]);
  const int64_t a = cells.point_cell[0], b = cells.point_cell[2], c = cells.point_cell[3];
  EXPECT_EQ(cells.cell_ix[b], 0);
  EXPECT_EQ(cells.cell_iy[b], 2);
  EXPECT_EQ(cells.cell_ix[c], 3);
  const auto mean = cellMean(pts, cells);
  EXPECT_NEAR(mean[a][0].item<float>(), 0.2f, 1e-6);
  EXPECT_NEAR(mean[a][1].item<float>(), 0.2f, 1e-6);
  const auto com = centresOfMass(mean, cells);
  // A: W = {A}, E = {A, B}, N = {A}, S = {A, C}, C = {A} (B is 2 cells away, C 3).
  const float expected_a[5][2] = {{0.2f, 0.2f}, {0.2f, 0.7f}, {0.2f, 0.2f}, {0.9f, 0.2f}, {0.2f, 0.2f}};
  for (int d = 0; d < 5; ++d) {
    EXPECT_NEAR(com[a][d][0].item<float>(), expected_a[d][0], 1e-6) << "direction " << d;
    EXPECT_NEAR(com[a][d][1].item<float>(), expected_a[d][1], 1e-6) << "direction " << d;
  }
  // B: W = {B, A}: ((0.2 + 0.2) / 2, (1.2 + 0.2) / 2); every other window is B alone.
  EXPECT_NEAR(com[b][0][1].item<float>(), 0.7f, 1e-6);
  for (int d = 1; d < 5; ++d) EXPECT_NEAR(com[b][d][1].item<float>(), 1.2f, 1e-6) << "direction " << d;
  // Attention: logits (0, ln 3, 0, 0, 0) put 3/7 on E and 1/7 on the others.
  auto logits = torch::zeros({3, 5});
  logits[a][1] = std::log(3.0f);
  const auto att = attendedPositions(com, logits);
  EXPECT_NEAR(att[a][0].item<float>(), (0.2f * 6 + 0.9f) / 7, 1e-6);
  EXPECT_NEAR(att[a][1].item<float>(), (0.2f * 4 + 0.7f * 3) / 7, 1e-6);
}

TEST(SmaTorch, CentresMatchBruteForce) {
  const SmaParams params{3, 0.5};
  const auto pts = randomPoints(60, 3, 2.0f);
  const std::vector<int32_t> batch(60, 0);
  const BevCells cells = buildBevCells(pts, batch, params);
  // Brute-force cells: integer coordinates and mean positions from the points alone.
  std::map<std::pair<int, int>, std::pair<std::array<double, 2>, int>> bf;
  for (int64_t i = 0; i < 60; ++i) {
    const float x = pts[i][0].item<float>(), y = pts[i][1].item<float>();
    auto& e = bf[{static_cast<int>(std::floor(x / 0.5f)), static_cast<int>(std::floor(y / 0.5f))}];
    e.first[0] += x, e.first[1] += y, ++e.second;
    const int64_t c = cells.point_cell[i];
    EXPECT_EQ(cells.cell_ix[c], static_cast<int>(std::floor(x / 0.5f)));
    EXPECT_EQ(cells.cell_iy[c], static_cast<int>(std::floor(y / 0.5f)));
  }
  ASSERT_EQ(static_cast<std::size_t>(cells.count), bf.size());
  const auto mean = cellMean(pts, cells);
  const auto com = centresOfMass(mean, cells);
  std::mt19937 rng(2);
  std::normal_distribution<float> g;
  auto logits = torch::empty({cells.count, 5});
  for (int64_t i = 0; i < logits.numel(); ++i) logits.view(-1)[i] = g(rng);
  const auto att = attendedPositions(com, logits);
  for (int64_t c = 0; c < cells.count; ++c) {
    const auto& own = bf.at({cells.cell_ix[c], cells.cell_iy[c]});
    EXPECT_NEAR(mean[c][0].item<double>(), own.first[0] / own.second, 1e-5);
    double ax = 0, ay = 0, z = 0;
    for (int d = 0; d < 5; ++d) z += std::exp(static_cast<double>(logits[c][d].item<float>()));
    for (int d = 0; d < 5; ++d) {
      double sx = 0, sy = 0;
      int n = 0;
      for (const auto& [key, e] : bf) {
        if (!inWindow(d, key.first - cells.cell_ix[c], key.second - cells.cell_iy[c], params.kernel_size)) continue;
        sx += e.first[0] / e.second;
        sy += e.first[1] / e.second;
        ++n;
      }
      ASSERT_GT(n, 0);  // the cell itself is in every window
      EXPECT_NEAR(com[c][d][0].item<double>(), sx / n, 1e-5);
      EXPECT_NEAR(com[c][d][1].item<double>(), sy / n, 1e-5);
      const double pi = std::exp(static_cast<double>(logits[c][d].item<float>())) / z;
      ax += pi * sx / n;
      ay += pi * sy / n;
    }
    EXPECT_NEAR(att[c][0].item<double>(), ax, 1e-5);
    EXPECT_NEAR(att[c][1].item<double>(), ay, 1e-5);
  }
}

TEST(SmaTorch, AgreesWithCoreSma) {
  const SmaParams params{7, 0.5};
  const auto pts = randomPoints(400, 11, 6.0f);
  const BevCells cells = buildBevCells(pts, std::vector<int32_t>(400, 0), params);
  const auto mean = cellMean(pts, cells);
  std::mt19937 rng(5);
  std::normal_distribution<float> g;
  auto logits = torch::empty({cells.count, 5});
  for (int64_t i = 0; i < logits.numel(); ++i) logits.view(-1)[i] = g(rng);
  const auto att = attendedPositions(centresOfMass(mean, cells), logits);

  const auto p = pts.contiguous();
  const std::vector<float> xy(p.data_ptr<float>(), p.data_ptr<float>() + p.numel());
  const pcl_smac::BevGrid grid(xy, 0.5f);
  ASSERT_EQ(static_cast<int64_t>(grid.cellCount()), cells.count);
  // Core cells are in (y, x) order: map them through the coordinates.
  std::vector<float> core_logits(grid.cellCount() * 5);
  std::vector<int64_t> to_torch(grid.cellCount());
  for (std::size_t c = 0; c < grid.cellCount(); ++c) {
    for (int64_t t = 0; t < cells.count; ++t)
      if (cells.cell_ix[t] == grid.coord(c).x && cells.cell_iy[t] == grid.coord(c).y) to_torch[c] = t;
    for (int d = 0; d < 5; ++d) core_logits[c * 5 + d] = logits[to_torch[c]][d].item<float>();
  }
  pcl_smac::SmaParams core_params;
  core_params.kernel_size = 7;
  const auto core = pcl_smac::sparseMultiDirectionalAttention(grid, core_logits, core_params);
  for (std::size_t c = 0; c < grid.cellCount(); ++c) {
    EXPECT_NEAR(core[2 * c], att[to_torch[c]][0].item<float>(), 1e-4);
    EXPECT_NEAR(core[2 * c + 1], att[to_torch[c]][1].item<float>(), 1e-4);
  }
}

TEST(SmaTorch, BatchItemsDoNotMix) {
  // The same positions in two batch items: cells are separate, centres identical.
  const auto pts = randomPoints(30, 7, 1.5f);
  const auto both = torch::cat({pts, pts}, 0);
  std::vector<int32_t> batch(60, 0);
  std::fill(batch.begin() + 30, batch.end(), 1);
  const BevCells cells = buildBevCells(both, batch, SmaParams());
  const BevCells single = buildBevCells(pts, std::vector<int32_t>(30, 0), SmaParams());
  EXPECT_EQ(cells.count, 2 * single.count);
  const auto com = centresOfMass(cellMean(both, cells), cells);
  for (int i = 0; i < 30; ++i)
    EXPECT_TRUE(torch::allclose(com[cells.point_cell[i]], com[cells.point_cell[i + 30]]));
}

TEST(SmaTorch, AttentionIsDifferentiable) {
  auto pts = randomPoints(40, 9, 1.0f).requires_grad_(true);
  const BevCells cells = buildBevCells(pts, std::vector<int32_t>(40, 0), SmaParams());
  auto logits = torch::zeros({cells.count, 5}).requires_grad_(true);
  const auto att = attendedPositions(centresOfMass(cellMean(pts, cells), cells), logits);
  att.sum().backward();
  ASSERT_TRUE(pts.grad().defined());
  EXPECT_GT(pts.grad().abs().sum().item<float>(), 0.0f);
  EXPECT_TRUE(logits.grad().defined());
  // Equal logits: the attended position is the mean of the five centres.
  const auto com = centresOfMass(cellMean(pts, cells), cells);
  EXPECT_TRUE(torch::allclose(att, com.mean(1), 1e-5, 1e-6));
}
