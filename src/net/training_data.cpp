#include "pcl_smac/net/training_data.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

#include "pcl_smac/core/error.h"

namespace pcl_smac::net {
namespace {
}

LabeledScan augment(const LabeledScan& scan, const AugmentParams& params, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const double angle = params.rotate ? uni(rng) * 2.0 * M_PI : 0.0;
  const bool flip = params.flip && uni(rng) < 0.5;
  const double scale = params.scale_min + (params.scale_max - params.scale_min) * uni(rng);
  // normal_distribution requires a positive stddev; it is only drawn from when jitter is on.
  const bool jitter = params.jitter_std > 0;
  std::normal_distribution<float> noise(0.0f, jitter ? static_cast<float>(params.jitter_std) : 1.0f);
  const float c = static_cast<float>(std::cos(angle) * scale), s = static_cast<float>(std::sin(angle) * scale);
  LabeledScan out;
  out.labels = scan.labels;
  out.cloud = scan.cloud;
  for (auto& p : out.cloud.points) {
    const float y = flip ? -p.y : p.y;
    const float x = p.x;
    p.x = c * x - s * y;
    p.y = s * x + c * y;
    p.z = static_cast<float>(p.z * scale);
    if (jitter) {
      p.x += noise(rng);
      p.y += noise(rng);
      p.z += noise(rng);
    }
  }
  if (params.remission_dropout > 0 && uni(rng) < params.remission_dropout && !out.cloud.empty()) {
    double sum = 0;
    for (const auto& p : out.cloud.points) sum += p.intensity;
    const float mean = static_cast<float>(sum / static_cast<double>(out.cloud.size()));
    for (auto& p : out.cloud.points) p.intensity = mean;
  }
  return out;
}

TrainingExample makeExample(const RangeImage& image, const LabeledScan& scan, const ClassConfig& classes) {
  if (scan.labels.size() != scan.cloud.size())
    throw Error("makeExample: " + std::to_string(scan.labels.size()) + " labels for " +
                std::to_string(scan.cloud.size()) + " points");
  TrainingExample ex;
  ex.height = image.height;
  ex.width = image.width;
  ex.input = image.input;
  ex.geometry = geometryChannels(image);
  const std::size_t n = image.pixelCount();
  ex.semantic.assign(n, 0);
  ex.instance.assign(n, 0);
  ex.offset.assign(n * 2, 0.0f);
  // Instances over the whole cloud: full label -> index; centroid = mean xy.
  std::unordered_map<std::uint32_t, int> index;
  std::vector<double> sx, sy, cnt;
  std::vector<int> point_instance(scan.cloud.size(), 0);
  for (std::size_t p = 0; p < scan.cloud.size(); ++p) {
    const std::uint32_t label = scan.labels[p];
    const int train = classes.toTrain(semanticOf(label));
    if (train <= 0 || !classes.isThing(train) || instanceOf(label) == 0) continue;
    const auto& pt = scan.cloud.points[p];
    if (!std::isfinite(pt.x) || !std::isfinite(pt.y) || !std::isfinite(pt.z)) continue;
    auto it = index.find(label);
    if (it == index.end()) {
      it = index.emplace(label, static_cast<int>(sx.size()) + 1).first;
      sx.push_back(0);
      sy.push_back(0);
      cnt.push_back(0);
    }
    const int k = it->second;
    sx[k - 1] += pt.x;
    sy[k - 1] += pt.y;
    cnt[k - 1] += 1;
    point_instance[p] = k;
  }
  ex.centroids.resize(sx.size() * 2);
  for (std::size_t k = 0; k < sx.size(); ++k) {
    ex.centroids[k * 2] = static_cast<float>(sx[k] / cnt[k]);
    ex.centroids[k * 2 + 1] = static_cast<float>(sy[k] / cnt[k]);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const int p = image.pixel_point[i];
    if (p < 0) continue;
    const int train = classes.toTrain(semanticOf(scan.labels[p]));
    ex.semantic[i] = train < 0 || classes.isIgnored(train) ? 0 : train;
    const int k = point_instance[p];
    if (k > 0) {
      ex.instance[i] = k;
      ex.offset[i * 2] = ex.centroids[(k - 1) * 2] - image.xyz[i * 3];
      ex.offset[i * 2 + 1] = ex.centroids[(k - 1) * 2 + 1] - image.xyz[i * 3 + 1];
    }
  }
  return ex;
}

int chooseCropColumn(const TrainingExample& ex, int width, double class_share, std::mt19937_64& rng) {
  if (width <= 0 || width > ex.width)
    throw Error("crop width " + std::to_string(width) + " does not fit in an image of width " +
                std::to_string(ex.width));
  const int last = ex.width - width;
  if (class_share > 0 && std::uniform_real_distribution<double>(0, 1)(rng) < class_share) {
    std::map<std::int64_t, std::size_t> count;  // pixels per present class, in class order (deterministic)
    for (const std::int64_t c : ex.semantic)
      if (c > 0) ++count[c];
    if (!count.empty()) {
      auto cls = count.begin();
      std::advance(cls, std::uniform_int_distribution<std::size_t>(0, count.size() - 1)(rng));
      // The k-th pixel of that class in row-major order.
      std::size_t k = std::uniform_int_distribution<std::size_t>(0, cls->second - 1)(rng), i = 0;
      for (;; ++i)
        if (ex.semantic[i] == cls->first && k-- == 0) break;
      const int centre = static_cast<int>(i % static_cast<std::size_t>(ex.width));
      const int shift = std::uniform_int_distribution<int>(-width / 4, width / 4)(rng);
      return std::clamp(centre - width / 2 + shift, 0, last);
    }
  }
  return std::uniform_int_distribution<int>(0, last)(rng);
}

TrainingExample cropColumns(const TrainingExample& ex, int col0, int width) {
  if (col0 < 0 || width <= 0 || col0 + width > ex.width)
    throw Error("crop [" + std::to_string(col0) + ", " + std::to_string(col0 + width) +
                ") does not fit in an image of width " + std::to_string(ex.width));
  TrainingExample c;
  c.height = ex.height;
  c.width = width;
  const std::size_t n = static_cast<std::size_t>(ex.height) * width;
  c.input.resize(n * 6);
  c.geometry.resize(n * 5);
  c.semantic.resize(n);
  c.instance.assign(n, 0);
  c.offset.resize(n * 2);
  std::unordered_map<int, int> renumber;
  for (int r = 0; r < ex.height; ++r)
    for (int col = 0; col < width; ++col) {
      const std::size_t s = static_cast<std::size_t>(r) * ex.width + col0 + col;
      const std::size_t d = static_cast<std::size_t>(r) * width + col;
      std::copy_n(&ex.input[s * 6], 6, &c.input[d * 6]);
      std::copy_n(&ex.geometry[s * 5], 5, &c.geometry[d * 5]);
      c.semantic[d] = ex.semantic[s];
      c.offset[d * 2] = ex.offset[s * 2];
      c.offset[d * 2 + 1] = ex.offset[s * 2 + 1];
      const int k = ex.instance[s];
      if (k > 0) {
        auto it = renumber.find(k);
        if (it == renumber.end()) {
          it = renumber.emplace(k, static_cast<int>(renumber.size()) + 1).first;
          c.centroids.push_back(ex.centroids[(k - 1) * 2]);
          c.centroids.push_back(ex.centroids[(k - 1) * 2 + 1]);
        }
        c.instance[d] = it->second;
      }
    }
  return c;
}

Batch collate(const std::vector<TrainingExample>& examples) {
  if (examples.empty()) throw Error("collate: empty batch");
  const int64_t B = static_cast<int64_t>(examples.size());
  const int64_t H = examples[0].height, W = examples[0].width;
  for (const auto& e : examples)
    if (e.height != H || e.width != W) throw Error("collate: examples of different sizes");
  Batch b;
  b.input = torch::empty({B, H, W, 6});
  b.geometry = torch::empty({B, H, W, 5});
  b.semantic = torch::empty({B, H, W}, torch::kLong);
  b.instance = torch::empty({B, H, W}, torch::kLong);
  auto offset = torch::empty({B, H, W, 2});
  const std::size_t n = static_cast<std::size_t>(H * W);
  for (int64_t i = 0; i < B; ++i) {
    const auto& e = examples[i];
    std::copy(e.input.begin(), e.input.end(), b.input.data_ptr<float>() + i * n * 6);
    std::copy(e.geometry.begin(), e.geometry.end(), b.geometry.data_ptr<float>() + i * n * 5);
    std::copy(e.semantic.begin(), e.semantic.end(), b.semantic.data_ptr<int64_t>() + i * n);
    std::copy(e.instance.begin(), e.instance.end(), b.instance.data_ptr<int64_t>() + i * n);
    std::copy(e.offset.begin(), e.offset.end(), offset.data_ptr<float>() + i * n * 2);
    b.centroids.push_back(
        torch::from_blob(const_cast<float*>(e.centroids.data()), {e.instanceCount(), 2}, torch::kFloat).clone());
  }
  // B x H x W x C memory is exactly channels_last B x C x H x W.
  b.input = b.input.permute({0, 3, 1, 2});
  b.geometry = b.geometry.permute({0, 3, 1, 2});
  b.offset = offset.permute({0, 3, 1, 2});
  return b;
}

}  // namespace pcl_smac::net
