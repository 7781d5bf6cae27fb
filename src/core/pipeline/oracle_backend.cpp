#include "pcl_smac/core/pipeline/oracle_backend.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <unordered_map>

#include "pcl_smac/core/error.h"

namespace pcl_smac {

GroundTruthOracleBackend::GroundTruthOracleBackend(const Cloud& cloud, std::vector<std::uint32_t> labels,
                                                   ClassConfig classes, SensorParams sensor, Options options)
    : labels_(std::move(labels)), classes_(std::move(classes)), sensor_(std::move(sensor)), options_(options) {
  if (labels_.size() != cloud.size())
    throw Error("GroundTruthOracleBackend: " + std::to_string(labels_.size()) + " labels for a cloud of " +
                std::to_string(cloud.size()) + " points");
  const std::size_t n = cloud.size();
  train_.assign(n, 0);
  offset_xy_.assign(2 * n, 0.0f);
  struct Acc {
    double x = 0, y = 0;
    std::size_t n = 0;
  };
  std::unordered_map<std::uint32_t, Acc> centres;
  for (std::size_t i = 0; i < n; ++i) {
    train_[i] = std::max(0, classes_.toTrain(semanticOf(labels_[i])));
    const auto& p = cloud[i];
    if (classes_.isThing(train_[i]) && instanceOf(labels_[i]) > 0 && std::isfinite(p.x) && std::isfinite(p.y)) {
      Acc& a = centres[labels_[i]];
      a.x += p.x;
      a.y += p.y;
      ++a.n;
    }
  }
  if (!options_.offsets) return;
  std::mt19937 rng(options_.seed);
  std::normal_distribution<float> noise(0.0f, options_.offset_noise_std > 0 ? options_.offset_noise_std : 1.0f);
  for (std::size_t i = 0; i < n; ++i) {
    const auto it = centres.find(labels_[i]);
    if (it == centres.end() || !classes_.isThing(train_[i]) || instanceOf(labels_[i]) == 0) continue;
    const auto& p = cloud[i];
    offset_xy_[2 * i] = static_cast<float>(it->second.x / it->second.n - p.x);
    offset_xy_[2 * i + 1] = static_cast<float>(it->second.y / it->second.n - p.y);
    if (options_.offset_noise_std > 0) {
      offset_xy_[2 * i] += noise(rng);
      offset_xy_[2 * i + 1] += noise(rng);
    }
  }
}

PixelPrediction GroundTruthOracleBackend::predict(const RangeImage& image) {
  if (image.point_pixel.size() != labels_.size())
    throw Error("GroundTruthOracleBackend: the range image has " + std::to_string(image.point_pixel.size()) +
                " points, the labels " + std::to_string(labels_.size()));
  PixelPrediction p;
  p.height = image.height;
  p.width = image.width;
  p.num_classes = classes_.numClasses();
  p.semantic.assign(image.pixelCount(), 0);
  p.offset_xy.assign(image.pixelCount() * 2, 0.0f);
  for (std::size_t q = 0; q < image.pixelCount(); ++q) {
    const std::int32_t i = image.pixel_point[q];
    if (i < 0) continue;
    p.semantic[q] = train_[i];
    p.offset_xy[2 * q] = offset_xy_[2 * i];
    p.offset_xy[2 * q + 1] = offset_xy_[2 * i + 1];
  }
  return p;
}

}  // namespace pcl_smac
