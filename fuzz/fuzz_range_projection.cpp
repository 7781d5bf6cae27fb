// Fuzzes RangeProjection and the KNN label transfer with arbitrary float bit patterns
// (NaN, Inf, denormals, huge values). The first 8 bytes pick the image geometry, the
// field of view and the KNN parameters; the rest is float32 x, y, z, intensity per
// point, followed by nothing else (per-pixel labels come from the point bytes).
// Checked: every map is in range and consistent, the closest point wins its pixel,
// and every transferred label is a valid class.
#include <cmath>
#include <cstring>

#include "fuzz_support.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/range/knn.h"
#include "pcl_smac/core/range/range_projection.h"

using pcl_smac::RangeImage;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 8) return 0;
  pcl_smac::SensorParams sensor = pcl_smac::SensorParams::vlp16();
  sensor.height = 1 + data[0] % 16;
  sensor.width = 1 + (data[1] | (data[2] << 8)) % 128;
  sensor.fov_up_deg = -89.0 + 179.0 * data[3] / 255.0;
  sensor.fov_down_deg = sensor.fov_up_deg - 1.0 - 88.0 * data[4] / 255.0;
  if (sensor.fov_down_deg < -90.0) sensor.fov_down_deg = -90.0;
  sensor.intensity_scale = data[5] % 2 ? 1.0 : 1.0 / 255.0;
  pcl_smac::KnnParams knn;
  knn.window = 1 + 2 * (data[6] % 4);  // 1, 3, 5, 7
  knn.k = 1 + data[7] % (knn.window * knn.window);
  knn.sigma = 0.5f + (data[7] >> 4);
  knn.cutoff = 0.5f + (data[6] >> 4);
  const int num_classes = 2 + data[5] % 30;

  pcl_smac::Cloud cloud;
  const std::size_t n = (size - 8) / 16;
  cloud.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    float f[4];
    std::memcpy(f, data + 8 + 16 * i, sizeof(f));
    cloud[i].x = f[0];
    cloud[i].y = f[1];
    cloud[i].z = f[2];
    cloud[i].intensity = f[3];
  }

  pcl_smac::RangeImage image;
  try {
    image = pcl_smac::RangeProjection(sensor).project(cloud);
  } catch (const pcl_smac::Error&) {
    // only an invalid sensor may be refused; the geometry above is always valid
    FUZZ_CHECK(false);
  }
  const std::size_t P = image.pixelCount();
  FUZZ_CHECK(image.height == sensor.height && image.width == sensor.width);
  FUZZ_CHECK(image.input.size() == P * RangeImage::kInputChannels);
  FUZZ_CHECK(image.point_pixel.size() == n && image.pixel_point.size() == P);
  std::size_t skipped = 0, valid = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t px = image.point_pixel[i];
    if (px < 0) {
      ++skipped;
      continue;
    }
    ++valid;
    FUZZ_CHECK(static_cast<std::size_t>(px) < P);
    const std::int32_t winner = image.pixel_point[px];
    FUZZ_CHECK(winner >= 0 && static_cast<std::size_t>(winner) < n);
    FUZZ_CHECK(image.point_pixel[winner] == px);
    const auto& p = cloud[i];
    const float r = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
    FUZZ_CHECK(std::isfinite(r) && r > 0.0f);
    FUZZ_CHECK(image.range[px] <= r);
  }
  FUZZ_CHECK(skipped == image.skipped_points);
  std::size_t occupied = 0;
  for (std::size_t q = 0; q < P; ++q) {
    if (image.pixel_point[q] < 0) {
      FUZZ_CHECK(image.range[q] == -1.0f && image.input[q * RangeImage::kInputChannels + 5] == 0.0f);
      continue;
    }
    ++occupied;
    FUZZ_CHECK(image.input[q * RangeImage::kInputChannels + 5] == 1.0f);
  }
  FUZZ_CHECK(occupied + image.lost_points.size() == valid);

  // Per-pixel labels in [0, num_classes), taken from the input bytes.
  std::vector<int> pixel_labels(P);
  for (std::size_t q = 0; q < P; ++q) pixel_labels[q] = data[q % size] % num_classes;
  const auto lookup = pcl_smac::pixelLookupLabels(image, pixel_labels);
  const auto transferred = pcl_smac::knnLabelTransfer(image, cloud, pixel_labels, num_classes, knn);
  FUZZ_CHECK(lookup.size() == n && transferred.size() == n);
  for (std::size_t i = 0; i < n; ++i) {
    FUZZ_CHECK(transferred[i] >= 0 && transferred[i] < num_classes);
    if (image.point_pixel[i] < 0) FUZZ_CHECK(transferred[i] == 0 && lookup[i] == 0);
  }
  return 0;
}
