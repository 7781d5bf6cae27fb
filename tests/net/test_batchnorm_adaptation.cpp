// AdaBN: the running statistics are replaced by those of the given images, whatever they
// were before; they follow the model's remission input, so a model that reads shape alone
// gets the same statistics from two scans that differ only in how their remission is
// spread; and no image is an error.
#include <random>

#include <gtest/gtest.h>

#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/net/batchnorm_adaptation.h"
#include "pcl_smac/net/image_tensors.h"
#include "test_support.h"
#include "tiny_model.h"

using namespace pcl_smac;
using namespace pcl_smac::net;

namespace {

LoadedModel tinyModel(ModelInfo::RemissionInput input) {
  LoadedModel m = pcl_smac_test::tinyModel(input, 7);
  m.net->eval();
  return m;
}

// The running means of every BatchNorm layer, concatenated.
std::vector<float> runningMeans(SmacNet& net) {
  std::vector<float> out;
  for (const auto& m : net->modules(false))
    if (auto* bn = dynamic_cast<torch::nn::BatchNorm2dImpl*>(m.get())) {
      const auto t = bn->running_mean.contiguous();
      out.insert(out.end(), t.data_ptr<float>(), t.data_ptr<float>() + t.numel());
    }
  return out;
}

// Points on a few rings, remission drawn from `u` (or all `constant` when it is >= 0).
Cloud scan(unsigned seed, float constant) {
  std::mt19937 rng(seed), remission(seed + 100);
  std::uniform_real_distribution<double> az(-180, 180), el(-24, 2), r(2, 40);
  std::uniform_real_distribution<float> u(0.0f, 0.6f);
  Cloud c;
  for (int i = 0; i < 1500; ++i) {
    auto p = pcl_smac_test::polarPoint(r(rng), az(rng), el(rng));
    p.intensity = constant >= 0 ? constant : u(remission);
    c.push_back(p);
  }
  return c;
}

double maxDifference(const std::vector<float>& a, const std::vector<float>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, static_cast<double>(std::abs(a[i] - b[i])));
  return d;
}

}  // namespace

TEST(BatchNormAdaptation, StatisticsComeFromTheImagesAndFollowTheRemissionInput) {
  const RangeProjection projection(tinyModel(ModelInfo::RemissionInput::kPerPixel).info.sensor);
  const RangeImage spread = projection.project(scan(1, -1.0f));
  double sum = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < spread.pixelCount(); ++i)
    if (spread.pixel_point[i] >= 0) sum += spread.remission[i], ++count;
  ASSERT_GT(count, 300u);
  const RangeImage flat = projection.project(scan(1, static_cast<float>(sum / static_cast<double>(count))));
  ASSERT_EQ(flat.pixel_point, spread.pixel_point);

  const auto adapted = [&](ModelInfo::RemissionInput input, const RangeImage& image) {
    LoadedModel m = tinyModel(input);
    adaptBatchNorm(m.net, {image}, m.info);
    EXPECT_FALSE(m.net->is_training());
    return runningMeans(m.net);
  };
  LoadedModel fresh = tinyModel(ModelInfo::RemissionInput::kPerPixel);
  const std::vector<float> before = runningMeans(fresh.net);
  const std::vector<float> per_pixel = adapted(ModelInfo::RemissionInput::kPerPixel, spread);
  ASSERT_EQ(per_pixel.size(), before.size());
  EXPECT_GT(maxDifference(per_pixel, before), 1e-3);
  // Adapting again, from the adapted statistics, gives the same ones (they are replaced).
  LoadedModel twice = tinyModel(ModelInfo::RemissionInput::kPerPixel);
  adaptBatchNorm(twice.net, {spread}, twice.info);
  adaptBatchNorm(twice.net, {spread}, twice.info);
  EXPECT_LT(maxDifference(runningMeans(twice.net), per_pixel), 1e-5);

  EXPECT_GT(maxDifference(adapted(ModelInfo::RemissionInput::kPerPixel, flat), per_pixel), 1e-4);
  EXPECT_LT(maxDifference(adapted(ModelInfo::RemissionInput::kScanMean, spread),
                          adapted(ModelInfo::RemissionInput::kScanMean, flat)),
            1e-5);
  // Both inputs: the average of the two passes' statistics.
  const std::vector<float> both = adapted(ModelInfo::RemissionInput::kBoth, spread);
  const std::vector<float> shape = adapted(ModelInfo::RemissionInput::kScanMean, spread);
  for (std::size_t i = 0; i < both.size(); ++i) ASSERT_NEAR(both[i], 0.5f * (per_pixel[i] + shape[i]), 1e-4f) << i;

  EXPECT_THROW(adaptBatchNorm(fresh.net, {}, fresh.info), Error);
}
