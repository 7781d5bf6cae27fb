// Label-shift adaptation: EM recovers the class priors of a sample drawn with other priors
// than the classifier's, and leaves them alone when they are the same; the offsets turn the
// posteriors into those of the new priors; the fitted temperature undoes a known
// over-confidence; malformed inputs are refused.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "pcl_smac/core/error.h"
#include "pcl_smac/core/pipeline/class_prior_shift.h"

using namespace pcl_smac;

namespace {

// Three classes with 1-D Gaussian features at -2, 0 and 2 (sd 1). Draws `n` samples with the
// class priors `draw`, and returns the exact log-posteriors under the priors `model` (the
// calibrated classifier of a source with those priors), times `scale` (scale > 1: an
// over-confident classifier). labels receives the true classes.
ClassLogits sample(int n, const std::vector<double>& draw, const std::vector<double>& model, double scale,
                   std::vector<int>* labels, unsigned seed) {
  std::mt19937 rng(seed);
  std::discrete_distribution<int> cls(draw.begin(), draw.end());
  std::normal_distribution<double> noise(0, 1);
  ClassLogits out(n, 3);
  for (int i = 0; i < n; ++i) {
    const int c = cls(rng);
    if (labels) labels->push_back(c);
    const double x = 2.0 * (c - 1) + noise(rng);
    for (int k = 0; k < 3; ++k) {
      const double mu = 2.0 * (k - 1);
      out(i, k) = static_cast<float>(scale * (std::log(model[k]) - 0.5 * (x - mu) * (x - mu)));
    }
  }
  return out;
}

}  // namespace

TEST(ClassPriorShift, EmRecoversThePriorsOfTheTargetSample) {
  const std::vector<double> source = {1.0 / 3, 1.0 / 3, 1.0 / 3}, target = {0.6, 0.3, 0.1};
  const ClassLogits logits = sample(20000, target, source, 1.0, nullptr, 1);
  const std::vector<double> naive = meanPosterior(logits);
  const PriorShiftEstimate e = estimateTargetPriors(logits, source);
  ASSERT_TRUE(e.converged);
  ASSERT_EQ(e.priors.size(), 3u);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(e.priors[c], target[c], 0.02) << c;
  // The mean posterior alone is pulled toward the source priors; EM is closer.
  EXPECT_LT(naive[0], target[0] - 0.03);
  EXPECT_LT(std::abs(e.priors[0] - target[0]), std::abs(naive[0] - target[0]));

  // The offsets re-weight the posteriors to the estimated priors: their mean over the
  // sample is then close to those priors.
  const std::vector<float> offsets = priorShiftLogitOffsets(source, e.priors);
  ClassLogits shifted = logits;
  for (Eigen::Index i = 0; i < shifted.rows(); ++i)
    for (int c = 0; c < 3; ++c) shifted(i, c) += offsets[c];
  const std::vector<double> after = meanPosterior(shifted);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(after[c], e.priors[c], 1e-3) << c;
}

TEST(ClassPriorShift, SamePriorsGiveNoOffsets) {
  const std::vector<double> priors = {0.5, 0.3, 0.2};
  const ClassLogits logits = sample(20000, priors, priors, 1.0, nullptr, 2);
  const std::vector<double> source = meanPosterior(sample(20000, priors, priors, 1.0, nullptr, 3));
  const PriorShiftEstimate e = estimateTargetPriors(logits, source);
  const std::vector<float> offsets = priorShiftLogitOffsets(source, e.priors);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(offsets[c], 0.0f, 0.05f) << c;
}

TEST(ClassPriorShift, OffsetsAreTheTemperedLogRatioAndSkipAbsentClasses) {
  const std::vector<float> o = priorShiftLogitOffsets({0.5, 0.25, 1e-9, 0.25}, {0.25, 0.5, 0.1, 0.15}, 2.0);
  ASSERT_EQ(o.size(), 4u);
  EXPECT_NEAR(o[0], 2.0 * std::log(0.5), 1e-6);
  EXPECT_NEAR(o[1], 2.0 * std::log(2.0), 1e-6);
  EXPECT_EQ(o[2], 0.0f);  // no source prior to divide by
  EXPECT_NEAR(o[3], 2.0 * std::log(0.6), 1e-6);
  // A class the source hardly has keeps weight 1 in EM: its prior stays the source's.
  const ClassLogits logits = sample(2000, {0.6, 0.3, 0.1}, {0.4, 0.3, 0.3}, 1.0, nullptr, 4);
  const PriorShiftEstimate e = estimateTargetPriors(logits, {0.5, 0.5, 0.0});
  EXPECT_NEAR(e.priors[2], 0.0, 1e-12);
}

TEST(ClassPriorShift, FittedTemperatureUndoesOverConfidence) {
  const std::vector<double> priors = {0.5, 0.3, 0.2};
  std::vector<int> labels;
  const ClassLogits sharp = sample(20000, priors, priors, 3.0, &labels, 5);
  EXPECT_NEAR(fitTemperature(sharp, labels), 3.0, 0.3);
  labels.clear();
  const ClassLogits calibrated = sample(20000, priors, priors, 1.0, &labels, 6);
  EXPECT_NEAR(fitTemperature(calibrated, labels), 1.0, 0.1);
  // Unlabelled rows (-1) are left out: the same fit with half the rows unlabelled.
  for (std::size_t i = 0; i < labels.size(); i += 2) labels[i] = -1;
  EXPECT_NEAR(fitTemperature(calibrated, labels), 1.0, 0.15);
}

TEST(ClassPriorShift, RefusesMalformedInput) {
  const ClassLogits none;
  EXPECT_THROW(meanPosterior(none), Error);
  const ClassLogits logits = sample(100, {0.5, 0.3, 0.2}, {0.5, 0.3, 0.2}, 1.0, nullptr, 7);
  EXPECT_THROW(meanPosterior(logits, 0.0), Error);
  EXPECT_THROW(estimateTargetPriors(logits, {0.5, 0.5}), Error);
  EXPECT_THROW(estimateTargetPriors(logits, {0.0, 0.0, 0.0}), Error);
  EXPECT_THROW(estimateTargetPriors(logits, {0.5, -0.1, 0.6}), Error);
  EXPECT_THROW(priorShiftLogitOffsets({0.5, 0.5}, {1.0}), Error);
  EXPECT_THROW(fitTemperature(logits, std::vector<int>(100, -1)), Error);
  EXPECT_THROW(fitTemperature(logits, std::vector<int>(99, 0)), Error);
  EXPECT_THROW(fitTemperature(logits, std::vector<int>(100, 0), 2.0, 1.0), Error);
}
