#include "pcl_smac/net/image_tensors.h"

namespace pcl_smac::net {

std::vector<float> geometryChannels(const RangeImage& image) {
  const std::size_t n = image.pixelCount();
  std::vector<float> g(n * 5, 0.0f);
  for (std::size_t i = 0; i < n; ++i) {
    if (image.pixel_point[i] < 0) continue;
    g[i * 5 + 0] = image.xyz[i * 3 + 0];
    g[i * 5 + 1] = image.xyz[i * 3 + 1];
    g[i * 5 + 2] = image.xyz[i * 3 + 2];
    g[i * 5 + 3] = image.range[i];
    g[i * 5 + 4] = 1.0f;
  }
  return g;
}

std::pair<torch::Tensor, torch::Tensor> imageTensors(const RangeImage& image) {
  const int64_t H = image.height, W = image.width;
  auto input = torch::from_blob(const_cast<float*>(image.input.data()), {1, H, W, 6}, torch::kFloat)
                   .clone()
                   .permute({0, 3, 1, 2});
  const auto g = geometryChannels(image);
  auto geometry = torch::from_blob(const_cast<float*>(g.data()), {1, H, W, 5}, torch::kFloat)
                      .clone()
                      .permute({0, 3, 1, 2});
  return {input, geometry};
}

void flattenRemission(torch::Tensor& input, const RangeImage& image, const ChannelNormalization& normalization) {
  constexpr int kRemissionChannel = 4, kOccupancyChannel = 5;
  double sum = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < image.pixelCount(); ++i)
    if (image.pixel_point[i] >= 0) sum += image.remission[i], ++count;
  if (count == 0) return;
  const double value = (sum / static_cast<double>(count) - normalization.mean[kRemissionChannel]) /
                       normalization.std[kRemissionChannel];
  input.select(1, kRemissionChannel).copy_(input.select(1, kOccupancyChannel) * value);
}

}  // namespace pcl_smac::net
