// Losses on tiny hand-computed cases: values and the sign of the gradients.
#include <cmath>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "pcl_smac/core/error.h"
#include "pcl_smac/net/losses.h"

using namespace pcl_smac::net;

namespace {
// Logits of a 1 x 3 x 1 x n image whose softmax is (0, p1, 1 - p1) per pixel (class 0 ~ 0).
torch::Tensor twoClassLogits(const std::vector<float>& p1) {
  const int64_t n = static_cast<int64_t>(p1.size());
  auto l = torch::full({1, 3, 1, n}, -40.0f);
  for (int64_t i = 0; i < n; ++i) {
    l[0][1][0][i] = std::log(p1[i]);
    l[0][2][0][i] = std::log(1.0f - p1[i]);
  }
  return l.requires_grad_(true);
}
}  // namespace

TEST(Losses, ClassWeightsInverseSqrtNormalised) {
  const auto w = classWeightsFromFrequencies({0.5, 0.04, 0.01}, {0}, 0.0);
  EXPECT_EQ(w[0], 0.0f);
  // 1/sqrt: 5 and 10, normalised to mean 1 -> 2/3 and 4/3.
  EXPECT_NEAR(w[1], 2.0 / 3.0, 1e-6);
  EXPECT_NEAR(w[2], 4.0 / 3.0, 1e-6);
}

TEST(Losses, ClassWeightsInversePowerOne) {
  // RangeNet++'s 1 / (f + eps): 25 and 100, normalised to mean 1 -> 0.4 and 1.6.
  const auto w = classWeightsFromFrequencies({0.5, 0.04, 0.01}, {0}, 0.0, 1.0);
  EXPECT_EQ(w[0], 0.0f);
  EXPECT_NEAR(w[1], 0.4, 1e-6);
  EXPECT_NEAR(w[2], 1.6, 1e-6);
  EXPECT_THROW(classWeightsFromFrequencies({0.5, 0.04}, {0}, 1e-3, 0.0), pcl_smac::Error);
}

TEST(Losses, WeightedCrossEntropyValueAndGradient) {
  // Two labelled pixels (class 1 with p=0.8, class 2 with p=0.7) and one ignored pixel.
  auto logits = twoClassLogits({0.8f, 0.3f, 0.5f});
  const auto labels = torch::tensor({1, 2, 0}, torch::kLong).reshape({1, 1, 3});
  const auto w = torch::tensor({0.0f, 1.0f, 3.0f});
  const auto loss = weightedCrossEntropy(logits, labels, w);
  const double expected = (1.0 * -std::log(0.8) + 3.0 * -std::log(0.7)) / 4.0;
  EXPECT_NEAR(loss.item<double>(), expected, 1e-5);
  loss.backward();
  const auto g = logits.grad();
  EXPECT_LT(g[0][1][0][0].item<float>(), 0.0f);  // raising the true class lowers the loss
  EXPECT_GT(g[0][2][0][0].item<float>(), 0.0f);
  EXPECT_LT(g[0][2][0][1].item<float>(), 0.0f);
  EXPECT_NEAR(g[0][1][0][2].item<float>(), 0.0f, 1e-7);  // ignored pixel: no gradient
}

TEST(Losses, LovaszGradOfSortedGroundTruth) {
  // gt sorted by decreasing error: [0, 1] -> Jaccard [0.5, 1] -> grad [0.5, 0.5].
  const auto g = lovaszGrad(torch::tensor({0.0f, 1.0f}));
  EXPECT_NEAR(g[0].item<float>(), 0.5f, 1e-6);
  EXPECT_NEAR(g[1].item<float>(), 0.5f, 1e-6);
}

TEST(Losses, LovaszSoftmaxHandComputed) {
  // Pixel 0 label 1, p1 = 0.8; pixel 1 label 2, p1 = 0.3 (p2 = 0.7).
  // Class 1: errors [0.2, 0.3] -> sorted gt [0, 1] -> grad [0.5, 0.5] -> 0.25.
  // Class 2: errors [0.2, 0.3] -> sorted gt [1, 0] -> grad [1, 0] -> 0.3. Mean 0.275.
  auto logits = twoClassLogits({0.8f, 0.3f});
  const auto labels = torch::tensor({1, 2}, torch::kLong).reshape({1, 1, 2});
  const auto loss = lovaszSoftmax(logits, labels);
  EXPECT_NEAR(loss.item<double>(), 0.275, 1e-5);
  loss.backward();
  EXPECT_LT(logits.grad()[0][1][0][0].item<float>(), 0.0f);  // more class 1 at pixel 0 helps
}

TEST(Losses, LovaszSoftmaxPerfectPredictionIsZero) {
  auto logits = twoClassLogits({0.999999f, 0.000001f});
  const auto labels = torch::tensor({1, 2}, torch::kLong).reshape({1, 1, 2});
  EXPECT_NEAR(lovaszSoftmax(logits, labels).item<double>(), 0.0, 1e-5);
}

TEST(Losses, TotalVariationOfTheErrorMap) {
  // E_u = (0, -0.2, 0.2), E_v = (0, 0.3, -0.3): sum |E_u - E_v| = 1.0 over one pair.
  auto logits = twoClassLogits({0.8f, 0.3f});
  const auto labels = torch::tensor({1, 2}, torch::kLong).reshape({1, 1, 2});
  const auto tv = totalVariation(logits, labels);
  EXPECT_NEAR(tv.item<double>(), 1.0, 1e-5);
  // Making each pixel more right (p1 up at pixel 0, p2 up at pixel 1) brings the two
  // error vectors together: both gradients are negative.
  tv.backward();
  EXPECT_LT(logits.grad()[0][1][0][0].item<float>(), 0.0f);
  EXPECT_LT(logits.grad()[0][2][0][1].item<float>(), 0.0f);
  // At pixel 0 the variation is (1.3 - p1) + (p2 + 0.3); dp1/dl1 = p1 p2 = 0.16 and
  // dp2/dl1 = -0.16, so d/dl1 = -0.32.
  EXPECT_NEAR(logits.grad()[0][1][0][0].item<float>(), -0.32f, 1e-4);
  // Same labels and same predictions: no variation; an ignored neighbour: no pair.
  auto same = twoClassLogits({0.6f, 0.6f});
  EXPECT_NEAR(totalVariation(same, torch::tensor({1, 1}, torch::kLong).reshape({1, 1, 2})).item<double>(), 0.0, 1e-6);
  EXPECT_EQ(totalVariation(logits, torch::tensor({1, 0}, torch::kLong).reshape({1, 1, 2})).item<double>(), 0.0);
}

TEST(Losses, OffsetL2OnMaskedPixels) {
  auto off = torch::tensor({1.0f, 0.0f, 2.0f, 0.0f}).reshape({1, 2, 1, 2}).requires_grad_(true);
  // pixel 0: (1, 2) vs target (0, 0) -> 5; pixel 1 masked out.
  const auto target = torch::zeros({1, 2, 1, 2});
  const auto mask = torch::tensor({true, false}).reshape({1, 1, 2});
  const auto loss = offsetL2(off, target, mask);
  EXPECT_NEAR(loss.item<double>(), 5.0, 1e-6);
  loss.backward();
  EXPECT_GT(off.grad()[0][0][0][0].item<float>(), 0.0f);
  EXPECT_EQ(off.grad()[0][0][0][1].item<float>(), 0.0f);
}

TEST(Losses, RepelTwoInstances) {
  // Centroids 4 m apart (d = 4). Instance 0 cells at x = 0 and 1, instance 1 at x = 3.
  // d^: 3 and 2 for instance 0 (hinges 1, 2 -> mean 1.5); 2 for instance 1 (hinge 2).
  SmaLossInput in;
  in.positions = torch::tensor({0.0f, 0.0f, 1.0f, 0.0f, 3.0f, 0.0f}).reshape({3, 2}).requires_grad_(true);
  in.instance = torch::tensor({0, 0, 1}, torch::kLong);
  in.centroids = torch::tensor({0.0f, 0.0f, 4.0f, 0.0f}).reshape({2, 2});
  const auto loss = repelLoss(in);
  EXPECT_NEAR(loss.item<double>(), 1.75, 1e-4);
  loss.backward();
  const auto g = in.positions.grad();
  EXPECT_GT(g[1][0].item<float>(), 0.0f);  // pushed towards -x, away from instance 1
  EXPECT_LT(g[2][0].item<float>(), 0.0f);  // pushed towards +x, away from instance 0
  // d(loss)/dx: 1/4 for cell 0, 1/4 + 1/2 for cell 1, -(1/4 + 1/4 + 1/2) for cell 2.
  EXPECT_NEAR(g[0][0].item<float>(), 0.25f, 1e-4);
  EXPECT_NEAR(g[1][0].item<float>(), 0.75f, 1e-4);
  EXPECT_NEAR(g[2][0].item<float>(), -1.0f, 1e-4);
}

TEST(Losses, RepelThreeInstances) {
  // A (0,0), B (10,0), C (0,3): d_A = 3, d_B = 10, d_C = 3. Cells at (0,0), (9,0), (0,2):
  // d^_A = 2, d^_B = 9, d^_C = 2 -> hinges 1, 1, 1 -> loss 1.
  SmaLossInput in;
  in.positions = torch::tensor({0.0f, 0.0f, 9.0f, 0.0f, 0.0f, 2.0f}).reshape({3, 2}).requires_grad_(true);
  in.instance = torch::tensor({0, 1, 2}, torch::kLong);
  in.centroids = torch::tensor({0.0f, 0.0f, 10.0f, 0.0f, 0.0f, 3.0f}).reshape({3, 2});
  const auto loss = repelLoss(in);
  EXPECT_NEAR(loss.item<double>(), 1.0, 1e-4);
  loss.backward();
  const auto g = in.positions.grad();
  EXPECT_GT(g[0][1].item<float>(), 0.0f);  // A moves away from C (down in y)
  EXPECT_LT(g[2][1].item<float>(), 0.0f);  // C moves away from A (up in y)
  EXPECT_LT(g[1][0].item<float>(), 0.0f);  // B moves away from A (+x)
  // At the ground-truth centroids nothing is penalised.
  SmaLossInput at;
  at.positions = in.centroids.clone();
  at.instance = in.instance;
  at.centroids = in.centroids;
  EXPECT_NEAR(repelLoss(at).item<double>(), 0.0, 1e-6);
}

TEST(Losses, RepelNeedsTwoInstances) {
  SmaLossInput in;
  in.positions = torch::tensor({0.0f, 0.0f, 1.0f, 0.0f}).reshape({2, 2});
  in.instance = torch::tensor({0, 0}, torch::kLong);
  in.centroids = torch::tensor({0.5f, 0.0f}).reshape({1, 2});
  EXPECT_EQ(repelLoss(in).item<double>(), 0.0);
}

TEST(Losses, AttractPullsCellsToTheirMean) {
  // Instance 0: cells at x = 0 and 2 (mean 1, distances 1); instance 1: one cell (0).
  SmaLossInput in;
  in.positions = torch::tensor({0.0f, 0.0f, 2.0f, 0.0f, 5.0f, 5.0f}).reshape({3, 2}).requires_grad_(true);
  in.instance = torch::tensor({0, 0, 1}, torch::kLong);
  in.centroids = torch::zeros({2, 2});
  const auto loss = attractLoss(in);
  EXPECT_NEAR(loss.item<double>(), 0.5, 1e-4);
  loss.backward();
  EXPECT_LT(in.positions.grad()[0][0].item<float>(), 0.0f);
  EXPECT_GT(in.positions.grad()[1][0].item<float>(), 0.0f);
}
