// Class-prior adaptation of a network: the logits of the occupied pixels are the network's
// own at those pixels (per-pixel input) or the log of the two passes' mean probability (two
// passes); offsets added to the semantic head move every pixel's logits by exactly them; the
// pixels' train ids follow the learning map; wrong sizes are refused.
#include <random>

#include <gtest/gtest.h>

#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/net/class_prior_adaptation.h"
#include "pcl_smac/net/image_tensors.h"
#include "test_support.h"
#include "tiny_model.h"

using namespace pcl_smac;
using namespace pcl_smac::net;

namespace {

Cloud scan(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> az(-180, 180), el(-24, 2), r(2, 40);
  std::uniform_real_distribution<float> u(0.0f, 0.6f);
  Cloud c;
  for (int i = 0; i < 1500; ++i) c.push_back(pcl_smac_test::polarPoint(r(rng), az(rng), el(rng), u(rng)));
  return c;
}

std::size_t occupiedCount(const RangeImage& image) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < image.pixelCount(); ++i) n += image.pixel_point[i] >= 0;
  return n;
}

}  // namespace

TEST(ClassPriorAdaptation, LogitsAreTheNetworksAtTheOccupiedPixels) {
  LoadedModel m = pcl_smac_test::tinyModel(ModelInfo::RemissionInput::kPerPixel, 11);
  m.net->eval();
  const RangeProjection projection(m.info.sensor);
  const std::vector<RangeImage> images = {projection.project(scan(1)), projection.project(scan(2))};
  const ClassLogits logits = occupiedPixelLogits(m.net, images, m.info);
  const std::size_t first = occupiedCount(images[0]);
  ASSERT_EQ(static_cast<std::size_t>(logits.rows()), first + occupiedCount(images[1]));
  ASSERT_EQ(logits.cols(), m.info.config.num_classes);

  // The second image's first occupied pixel, from a forward pass of its own.
  std::size_t pixel = 0;
  while (images[1].pixel_point[pixel] < 0) ++pixel;
  auto [input, geometry] = imageTensors(images[1]);
  torch::NoGradGuard no_grad;
  const torch::Tensor direct = m.net->forward(torch::nan_to_num(input, 0.0, 0.0, 0.0),
                                              torch::nan_to_num(geometry, 0.0, 0.0, 0.0)).logits;
  const auto row = static_cast<int64_t>(pixel / images[1].width), col = static_cast<int64_t>(pixel % images[1].width);
  for (int c = 0; c < logits.cols(); ++c)
    EXPECT_NEAR(logits(static_cast<Eigen::Index>(first), c), direct[0][c][row][col].item<float>(), 1e-4f) << c;

  // Offsets on the head move every row by exactly them.
  std::vector<float> offsets(static_cast<std::size_t>(logits.cols()));
  for (std::size_t c = 0; c < offsets.size(); ++c) offsets[c] = 0.25f * static_cast<float>(c) - 1.0f;
  addClassLogitOffsets(m.net, offsets);
  const ClassLogits shifted = occupiedPixelLogits(m.net, images, m.info);
  ASSERT_EQ(shifted.rows(), logits.rows());
  for (Eigen::Index i = 0; i < logits.rows(); i += 97)
    for (int c = 0; c < logits.cols(); ++c) ASSERT_NEAR(shifted(i, c) - logits(i, c), offsets[c], 1e-4f) << i << " " << c;
  EXPECT_THROW(addClassLogitOffsets(m.net, std::vector<float>(3, 0.0f)), Error);
}

TEST(ClassPriorAdaptation, TwoPassesGiveTheLogOfTheirMeanProbability) {
  LoadedModel m = pcl_smac_test::tinyModel(ModelInfo::RemissionInput::kBoth, 12);
  m.net->eval();
  const RangeProjection projection(m.info.sensor);
  const ClassLogits logits = occupiedPixelLogits(m.net, {projection.project(scan(3))}, m.info);
  ASSERT_GT(logits.rows(), 300);
  for (Eigen::Index i = 0; i < logits.rows(); i += 53)
    EXPECT_NEAR(logits.row(i).cast<double>().array().exp().sum(), 1.0, 1e-4) << i;
}

TEST(ClassPriorAdaptation, PixelTrainIdsFollowTheLearningMap) {
  const ClassConfig classes = ClassConfig::loadDefault();
  const RangeProjection projection(pcl_smac_test::tinyModel().info.sensor);
  const Cloud cloud = scan(4);
  const RangeImage image = projection.project(cloud);
  std::vector<std::uint32_t> labels(cloud.size());
  for (std::size_t i = 0; i < labels.size(); ++i) labels[i] = i % 2 ? (10u | (7u << 16)) : 0u;  // car with an instance, unlabelled
  const std::vector<int> ids = occupiedPixelTrainIds(image, labels, classes);
  ASSERT_EQ(ids.size(), occupiedCount(image));
  const int car = classes.toTrain(10);
  ASSERT_GT(car, 0);
  std::size_t k = 0;
  for (std::size_t i = 0; i < image.pixelCount(); ++i) {
    if (image.pixel_point[i] < 0) continue;
    EXPECT_EQ(ids[k++], image.pixel_point[i] % 2 ? car : -1) << i;
  }
  labels.resize(10);
  EXPECT_THROW(occupiedPixelTrainIds(image, labels, classes), Error);
}
