// Inference through the net backend and the whole pipeline never crashes on empty,
// one-point or NaN-laden clouds, and its outputs have the documented shapes.
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "pcl_smac/core/error.h"
#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/core/pipeline/panoptic_pipeline.h"
#include "pcl_smac/net/image_tensors.h"
#include "pcl_smac/net/net_backend.h"
#include "test_support.h"
#include "tiny_model.h"

using namespace pcl_smac;
using namespace pcl_smac::net;

namespace {
// A tiny random model on a coarse 16 x 128 HDL-64E-like image (inference stays fast).
std::shared_ptr<NetBackend> tinyBackend() {
  auto backend = std::make_shared<NetBackend>(pcl_smac_test::tinyModel(), "tiny");
  backend->setNumberOfThreads(2);
  return backend;
}

PanopticPipeline tinyPipeline(const std::shared_ptr<NetBackend>& backend) {
  PanopticParams params;
  return PanopticPipeline(backend, ClassConfig::loadDefault(), params);
}

// Points on a few rings around the sensor, with their labels ignored.
Cloud ringCloud(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> az(-180, 180), el(-24, 2), r(2, 40);
  Cloud c;
  for (std::size_t i = 0; i < n; ++i) c.push_back(pcl_smac_test::polarPoint(r(rng), az(rng), el(rng)));
  return c;
}

void expectValid(const PanopticResult& r, const Cloud& cloud, const ClassConfig& classes) {
  ASSERT_EQ(r.labels.size(), cloud.size());
  ASSERT_EQ(r.points.semantic.size(), cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud[i];
    const int train = r.points.semantic[i];
    EXPECT_GE(train, 0);
    EXPECT_LT(train, classes.numClasses());
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      EXPECT_EQ(train, 0) << "point " << i << " is not finite but got a class";
      EXPECT_EQ(r.points.instance[i], 0u);
    }
  }
}
}  // namespace

TEST(NetBackend, PredictionShapes) {
  auto backend = tinyBackend();
  const RangeProjection projection(backend->sensor());
  const Cloud cloud = ringCloud(500, 1);
  const RangeImage image = projection.project(cloud);
  const PixelPrediction p = backend->predict(image);
  const std::size_t n = 16 * 128;
  EXPECT_EQ(p.height, 16);
  EXPECT_EQ(p.width, 128);
  EXPECT_EQ(p.semantic.size(), n);
  EXPECT_EQ(p.offset_xy.size(), 2 * n);
  EXPECT_EQ(p.feature_dim, 4);
  EXPECT_EQ(p.features.size(), 4 * n);
  for (std::size_t i = 0; i < n; ++i) {
    if (image.pixel_point[i] < 0) {
      EXPECT_EQ(p.semantic[i], 0) << "empty pixel " << i << " got a class";
    }
    EXPECT_GE(p.semantic[i], 0);
    EXPECT_LT(p.semantic[i], p.num_classes);
  }
  // SMA head: 5 logits per cell; a wrong feature count is an error, not a crash.
  EXPECT_EQ(backend->smaAttentionLogits(std::vector<float>(3 * 4, 0.5f), 3).size(), 15u);
  EXPECT_TRUE(backend->smaAttentionLogits({}, 0).empty());
  EXPECT_THROW(backend->smaAttentionLogits(std::vector<float>(5, 0.0f), 3), pcl_smac::Error);
}

TEST(NetBackend, EmptyCloud) {
  auto backend = tinyBackend();
  const auto pipeline = tinyPipeline(backend);
  const Cloud empty;
  const PanopticResult r = pipeline.segment(empty);
  EXPECT_TRUE(r.labels.empty());
  EXPECT_EQ(r.instance_count, 0u);
}

TEST(NetBackend, OnePointCloud) {
  auto backend = tinyBackend();
  const auto pipeline = tinyPipeline(backend);
  Cloud one;
  one.push_back(pcl_smac_test::polarPoint(10.0, 30.0, -5.0));
  const PanopticResult r = pipeline.segment(one);
  expectValid(r, one, pipeline.classes());
}

TEST(NetBackend, NaNLadenClouds) {
  auto backend = tinyBackend();
  const auto pipeline = tinyPipeline(backend);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  // Every point NaN.
  Cloud all_nan;
  for (int i = 0; i < 50; ++i) {
    pcl::PointXYZI p;
    p.x = p.y = p.z = nan;
    p.intensity = nan;
    all_nan.push_back(p);
  }
  expectValid(pipeline.segment(all_nan), all_nan, pipeline.classes());
  // A real-looking cloud where every third point has a NaN / Inf coordinate or intensity.
  Cloud mixed = ringCloud(3000, 2);
  for (std::size_t i = 0; i < mixed.size(); i += 3) {
    switch ((i / 3) % 5) {
      case 0: mixed[i].x = nan; break;
      case 1: mixed[i].z = inf; break;
      case 2: mixed[i].intensity = nan; break;
      case 3: mixed[i].intensity = -inf; break;
      default: mixed[i].y = -inf; break;
    }
  }
  expectValid(pipeline.segment(mixed), mixed, pipeline.classes());
  // The sample scan with NaNs sprinkled in and one enormous (finite) point.
  Cloud sample;
  readBin(std::string(PCL_SMAC_SOURCE_DIR) + "/data/samples/sim_hdl64.bin", sample);
  for (std::size_t i = 0; i < sample.size(); i += 97) sample[i].y = nan;
  sample[5].x = 3e37f;
  sample[6].intensity = 1e38f;
  expectValid(pipeline.segment(sample), sample, pipeline.classes());
}

TEST(NetBackend, RangeImageOfTheWrongSizeIsAnError) {
  auto backend = tinyBackend();
  RangeImage image = RangeProjection(backend->sensor()).project(ringCloud(100, 4));
  image.input.resize(image.input.size() - 6);
  EXPECT_THROW(backend->predict(image), pcl_smac::Error);
}

// A model that reads shape alone sees every pixel's remission as the image's mean: two scans
// with the same points and the same mean remission, spread differently, give the same
// prediction; a per-pixel model tells them apart.
TEST(NetBackend, ScanMeanRemissionModelReadsShapeAlone) {
  Cloud spread = ringCloud(800, 4), flat = spread;
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(0.0f, 0.6f);
  for (auto& p : spread) p.intensity = u(rng);
  auto per_pixel = tinyBackend();
  const RangeProjection projection(per_pixel->sensor());
  const RangeImage spread_image = projection.project(spread);
  double sum = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < spread_image.pixelCount(); ++i)
    if (spread_image.pixel_point[i] >= 0) sum += spread_image.remission[i], ++count;
  ASSERT_GT(count, 100u);
  for (auto& p : flat) p.intensity = static_cast<float>(sum / static_cast<double>(count));
  const RangeImage flat_image = projection.project(flat);
  ASSERT_EQ(flat_image.pixel_point, spread_image.pixel_point);

  EXPECT_NE(per_pixel->predict(spread_image).features, per_pixel->predict(flat_image).features);

  NetBackend shape_alone(pcl_smac_test::tinyModel(ModelInfo::RemissionInput::kScanMean, 3), "shape alone");
  const PixelPrediction a = shape_alone.predict(spread_image), b = shape_alone.predict(flat_image);
  ASSERT_EQ(a.features.size(), b.features.size());
  for (std::size_t i = 0; i < a.features.size(); ++i) ASSERT_NEAR(a.features[i], b.features[i], 1e-5f) << i;
  EXPECT_EQ(a.semantic, b.semantic);
  // The flattened per-pixel model on the flat scan is the shape-alone model on either.
  EXPECT_EQ(per_pixel->predict(flat_image).semantic, a.semantic);
}

// A model that reads both inputs runs the network on the per-pixel and on the scan-mean
// remission and averages the two: its offsets and features are the mean of what the same
// weights give in each mode alone, and where the two modes agree on a pixel's class, so
// does the average.
TEST(NetBackend, BothRemissionInputsAverageThePerPixelAndScanMeanPasses) {
  Cloud cloud = ringCloud(800, 4);
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 0.6f);
  for (auto& p : cloud) p.intensity = u(rng);
  const auto backend = [](ModelInfo::RemissionInput mode) {
    return std::make_unique<NetBackend>(pcl_smac_test::tinyModel(mode, 5), toString(mode));
  };
  auto per_pixel = backend(ModelInfo::RemissionInput::kPerPixel);
  auto scan_mean = backend(ModelInfo::RemissionInput::kScanMean);
  auto both = backend(ModelInfo::RemissionInput::kBoth);
  const RangeImage image = RangeProjection(per_pixel->sensor()).project(cloud);
  const PixelPrediction a = per_pixel->predict(image), b = scan_mean->predict(image), c = both->predict(image);
  ASSERT_NE(a.features, b.features);
  ASSERT_EQ(c.features.size(), a.features.size());
  for (std::size_t i = 0; i < c.features.size(); ++i)
    ASSERT_NEAR(c.features[i], 0.5f * (a.features[i] + b.features[i]), 1e-5f) << i;
  for (std::size_t i = 0; i < c.offset_xy.size(); ++i)
    ASSERT_NEAR(c.offset_xy[i], 0.5f * (a.offset_xy[i] + b.offset_xy[i]), 1e-5f) << i;
  std::size_t agreed = 0;
  for (std::size_t i = 0; i < c.semantic.size(); ++i)
    if (image.pixel_point[i] >= 0 && a.semantic[i] == b.semantic[i]) {
      EXPECT_EQ(c.semantic[i], a.semantic[i]) << i;
      ++agreed;
    }
  EXPECT_GT(agreed, 100u);
  // Two images in one batch give what each gives alone.
  const auto pair = both->predictBatch({&image, &image});
  for (const PixelPrediction& p : pair)
    for (std::size_t i = 0; i < c.features.size(); ++i) ASSERT_NEAR(p.features[i], c.features[i], 1e-5f) << i;
}

// Test-time mirroring averages the network over the scan and its mirror image, so it gives the
// mirror image's prediction mirrored: on a scan and on the same scan mirrored (y -> -y, columns
// reversed; built here from the projected image's arrays), classes match column for column and
// the offsets match with dy negated. The plain network is not mirror-symmetric, so a mirrored
// pass that did not mirror the input right would break this.
TEST(NetBackend, MirrorAverageGivesTheMirrorImagesPredictionMirrored) {
  Cloud cloud = ringCloud(1500, 6);
  std::mt19937 rng(12);
  std::uniform_real_distribution<float> u(0.0f, 0.6f);
  for (auto& p : cloud) p.intensity = u(rng);
  NetInferenceOptions options;
  options.mirror_average = true;
  NetBackend plain(pcl_smac_test::tinyModel(ModelInfo::RemissionInput::kPerPixel, 7), "plain");
  NetBackend averaged(pcl_smac_test::tinyModel(ModelInfo::RemissionInput::kPerPixel, 7), "mirror-averaged", options);
  const RangeProjection projection(plain.sensor(), plain.info().normalization);
  const RangeImage image = projection.project(cloud);
  const int H = image.height, W = image.width;
  RangeImage mirrored = image;
  const ChannelNormalization& norm = plain.info().normalization;
  for (int r = 0; r < H; ++r)
    for (int c = 0; c < W; ++c) {
      const std::size_t to = static_cast<std::size_t>(r * W + c), from = static_cast<std::size_t>(r * W + (W - 1 - c));
      mirrored.pixel_point[to] = image.pixel_point[from];
      mirrored.range[to] = image.range[from];
      mirrored.remission[to] = image.remission[from];
      for (int k = 0; k < 3; ++k) mirrored.xyz[to * 3 + k] = image.xyz[from * 3 + k] * (k == 1 ? -1.0f : 1.0f);
      for (int k = 0; k < RangeImage::kInputChannels; ++k)
        mirrored.input[to * RangeImage::kInputChannels + k] = image.input[from * RangeImage::kInputChannels + k];
      if (mirrored.pixel_point[to] >= 0)
        mirrored.input[to * RangeImage::kInputChannels + 2] = (mirrored.xyz[to * 3 + 1] - norm.mean[2]) / norm.std[2];
    }
  const auto mirrorIndex = [W](std::size_t i) {
    const std::size_t r = i / static_cast<std::size_t>(W), c = i % static_cast<std::size_t>(W);
    return r * static_cast<std::size_t>(W) + (static_cast<std::size_t>(W) - 1 - c);
  };
  const auto asymmetry = [&](const PixelPrediction& a, const PixelPrediction& b) {
    double worst = 0;
    std::size_t occupied = 0, same_class = 0;
    for (std::size_t i = 0; i < a.semantic.size(); ++i) {
      if (image.pixel_point[i] < 0) continue;
      const std::size_t j = mirrorIndex(i);
      ++occupied;
      same_class += a.semantic[i] == b.semantic[j];
      worst = std::max(worst, static_cast<double>(std::abs(a.offset_xy[i * 2] - b.offset_xy[j * 2])));
      worst = std::max(worst, static_cast<double>(std::abs(a.offset_xy[i * 2 + 1] + b.offset_xy[j * 2 + 1])));
    }
    return std::make_pair(worst, static_cast<double>(same_class) / static_cast<double>(occupied));
  };
  const auto [plain_offsets, plain_classes] = asymmetry(plain.predict(image), plain.predict(mirrored));
  EXPECT_GT(plain_offsets, 1e-3);
  const auto [offsets, classes] = asymmetry(averaged.predict(image), averaged.predict(mirrored));
  EXPECT_LT(offsets, 1e-4);
  EXPECT_GT(classes, 0.999);
  EXPECT_GE(classes, plain_classes);
}

// A model that normalises with each scan's own BatchNorm statistics gives, for one scan, what
// the network gives in training mode (BatchNorm over the batch of that one image), whatever
// its running statistics hold; in a batch, each image keeps its own statistics.
TEST(NetBackend, ScanBatchNormStatisticsAreEachImagesOwn) {
  const auto scanModel = [] {
    LoadedModel m = pcl_smac_test::tinyModel(ModelInfo::RemissionInput::kPerPixel, 8);
    m.info.batch_norm_statistics = ModelInfo::BatchNormStatistics::kScan;
    torch::NoGradGuard no_grad;
    for (const auto& b : m.net->named_buffers())  // running statistics far from any image's
      if (b.key().find("running_mean") != std::string::npos) b.value().fill_(3.0);
      else if (b.key().find("running_var") != std::string::npos) b.value().fill_(0.01);
    return m;
  };
  Cloud cloud = ringCloud(1500, 7), other = ringCloud(900, 8);
  std::mt19937 rng(13);
  std::uniform_real_distribution<float> u(0.0f, 0.6f);
  for (auto& p : cloud) p.intensity = u(rng);
  for (auto& p : other) p.intensity = 0.5f * u(rng);
  NetBackend scan_statistics(scanModel(), "scan statistics");
  const RangeProjection projection(scan_statistics.sensor(), scan_statistics.info().normalization);
  const RangeImage image = projection.project(cloud), second = projection.project(other);
  const PixelPrediction p = scan_statistics.predict(image);

  LoadedModel reference = scanModel();
  reference.net->train();
  NetOutput out;
  {
    torch::NoGradGuard no_grad;
    auto [input, geometry] = imageTensors(image);
    out = reference.net->forward(torch::nan_to_num(input, 0.0, 0.0, 0.0), torch::nan_to_num(geometry, 0.0, 0.0, 0.0));
  }
  const auto semantic = out.logits.argmax(1).to(torch::kInt).contiguous();
  const auto offsets = out.offsets.permute({0, 2, 3, 1}).contiguous();
  std::size_t occupied = 0, same = 0;
  double worst = 0;
  for (std::size_t i = 0; i < p.semantic.size(); ++i) {
    if (image.pixel_point[i] < 0) continue;
    ++occupied;
    same += p.semantic[i] == semantic.data_ptr<int>()[i];
    for (int k = 0; k < 2; ++k)
      worst = std::max(worst, static_cast<double>(std::abs(p.offset_xy[i * 2 + k] - offsets.data_ptr<float>()[i * 2 + k])));
  }
  ASSERT_GT(occupied, 100u);
  EXPECT_GT(static_cast<double>(same) / static_cast<double>(occupied), 0.999);
  EXPECT_LT(worst, 1e-4);

  // The running statistics are not what it normalises with: the same weights read with them
  // predict otherwise.
  LoadedModel running = scanModel();
  running.info.batch_norm_statistics = ModelInfo::BatchNormStatistics::kRunning;
  EXPECT_NE(NetBackend(std::move(running), "running statistics").predict(image).semantic, p.semantic);

  // Two different scans in one batch: each is normalised as it is alone.
  const PixelPrediction q = scan_statistics.predict(second);
  const auto pair = scan_statistics.predictBatch({&image, &second});
  for (std::size_t i = 0; i < p.offset_xy.size(); ++i) {
    ASSERT_NEAR(pair[0].offset_xy[i], p.offset_xy[i], 1e-4f) << i;
    ASSERT_NEAR(pair[1].offset_xy[i], q.offset_xy[i], 1e-4f) << i;
  }
}
