#include "pcl_smac/core/range/range_projection.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>

#include "pcl_smac/core/error.h"
#include "pcl_smac/core/range/laser_runs.h"
#include "pcl_smac/core/pipeline/threads.h"

namespace pcl_smac {

RangeImageCrop::RangeImageCrop(const RangeImage& image, int col0, int width)
    : image_(&image), col0_(col0), width_(width) {
  if (col0 < 0 || width <= 0 || col0 + width > image.width)
    throw Error("crop [" + std::to_string(col0) + ", " + std::to_string(col0 + width) +
                ") does not fit an image of width " + std::to_string(image.width));
}

void RangeImageCrop::copyInput(float* dst) const {
  constexpr int C = RangeImage::kInputChannels;
  for (int r = 0; r < image_->height; ++r)
    std::memcpy(dst + static_cast<std::size_t>(r) * width_ * C, image_->input.data() + fullIndex(r, 0) * C,
                sizeof(float) * width_ * C);
}

RangeProjection::RangeProjection(SensorParams sensor, ChannelNormalization normalization)
    : sensor_(std::move(sensor)), norm_(normalization) {
  sensor_.validate();
}

int RangeProjection::rowOf(float pitch) const {
  const float fov_up = static_cast<float>(sensor_.fov_up_deg / 180.0 * M_PI);
  const float fov_down = static_cast<float>(sensor_.fov_down_deg / 180.0 * M_PI);
  const float fov = std::fabs(fov_down) + std::fabs(fov_up);
  const float py = (1.0f - (pitch + std::fabs(fov_down)) / fov) * static_cast<float>(sensor_.height);
  return static_cast<int>(std::floor(py));
}

void RangeProjection::assignLaserRows(const Cloud& cloud, const std::vector<LaserRun>& runs, RangeImage& img) const {
  if (static_cast<int>(runs.size()) != sensor_.height) return;  // not in laser order: by elevation
  // Each laser's median elevation (NaN: no projected point).
  std::vector<float> median(runs.size(), std::numeric_limits<float>::quiet_NaN());
  std::vector<float> pitch;
  for (std::size_t l = 0; l < runs.size(); ++l) {
    const LaserRun& run = runs[l];
    pitch.clear();
    if (run.end > cloud.size() || run.begin > run.end) throw Error("RangeProjection: a laser run lies outside the cloud");
    for (std::size_t i = run.begin; i < run.end; ++i) {
      if (img.point_pixel[i] < 0) continue;
      const auto& p = cloud[i];
      pitch.push_back(std::asin(std::clamp(p.z / std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z), -1.0f, 1.0f)));
    }
    if (pitch.empty()) continue;
    const auto mid = pitch.begin() + static_cast<std::ptrdiff_t>(pitch.size() / 2);
    std::nth_element(pitch.begin(), mid, pitch.end());
    median[l] = *mid;
  }
  // The row of each laser: its median's, or (by rank) its place in descending median order,
  // ties to the earlier run.
  std::vector<int> laser_row(runs.size(), -1);
  if (sensor_.row_assignment == RowAssignment::kLaserRank) {
    std::vector<std::size_t> order;
    for (std::size_t l = 0; l < runs.size(); ++l)
      if (!std::isnan(median[l])) order.push_back(l);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return median[a] > median[b]; });
    for (std::size_t k = 0; k < order.size(); ++k) laser_row[order[k]] = static_cast<int>(k);
  } else {
    for (std::size_t l = 0; l < runs.size(); ++l)
      if (!std::isnan(median[l])) laser_row[l] = std::clamp(rowOf(median[l]), 0, sensor_.height - 1);
  }
  for (std::size_t l = 0; l < runs.size(); ++l) {
    const LaserRun& run = runs[l];
    const int row = laser_row[l];
    if (row < 0) continue;
    for (std::size_t i = run.begin; i < run.end; ++i) {
      const std::int32_t px = img.point_pixel[i];
      if (px >= 0) img.point_pixel[i] = static_cast<std::int32_t>(img.index(row, px % img.width));
    }
  }
}

bool RangeProjection::pixelOf(float x, float y, float z, int& row, int& col, bool* out_of_fov) const {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) return false;
  // float32 arithmetic throughout, as the reference (numpy on float32 scans) does.
  const float depth = std::sqrt(x * x + y * y + z * z);
  if (!(depth > 0.0f) || !std::isfinite(depth)) return false;
  const float yaw = -std::atan2(y, x);
  const float pitch = std::asin(std::clamp(z / depth, -1.0f, 1.0f));
  const float px = 0.5f * (yaw / static_cast<float>(M_PI) + 1.0f) * static_cast<float>(sensor_.width);
  const int c = static_cast<int>(std::floor(px));
  const int r = rowOf(pitch);
  if (out_of_fov) *out_of_fov = r < 0 || r > sensor_.height - 1;
  col = std::clamp(c, 0, sensor_.width - 1);
  row = std::clamp(r, 0, sensor_.height - 1);
  return true;
}

RangeImage RangeProjection::project(const Cloud& cloud, int threads) const {
  return project(cloud, sensor_.rowsByLaser() ? splitLaserRuns(cloud) : std::vector<LaserRun>(), threads);
}

RangeImage RangeProjection::project(const Cloud& cloud, const std::vector<LaserRun>& runs, int threads) const {
  RangeImage img;
  img.height = sensor_.height;
  img.width = sensor_.width;
  const std::size_t P = img.pixelCount();
  const std::size_t N = cloud.size();
  if (N > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    throw Error("RangeProjection: " + std::to_string(N) + " points exceed the int32 point index");
  img.range.assign(P, -1.0f);
  img.xyz.assign(P * 3, 0.0f);
  img.remission.assign(P, -1.0f);
  img.pixel_point.assign(P, -1);
  img.point_pixel.assign(N, -1);
  img.input.assign(P * RangeImage::kInputChannels, 0.0f);

  std::vector<float> depth(N, 0.0f);
  // Each point's pixel on its own (OpenMP, the runtime of the rest of the pipeline); the
  // order-dependent parts below run in point order.
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(N);
  std::size_t skipped = 0, out_of_fov = 0;
#pragma omp parallel for num_threads(threads > 0 ? threads : availableCores()) schedule(static) \
    reduction(+ : skipped, out_of_fov) if (N > 16384)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const auto& p = cloud[i];
    int row = 0, col = 0;
    bool oof = false;
    if (!pixelOf(p.x, p.y, p.z, row, col, &oof)) {
      ++skipped;
      continue;
    }
    out_of_fov += oof;
    img.point_pixel[i] = static_cast<std::int32_t>(img.index(row, col));
    depth[i] = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
  }
  img.skipped_points += skipped;
  img.out_of_fov_points += out_of_fov;
  if (sensor_.rowsByLaser()) assignLaserRows(cloud, runs, img);
  std::vector<std::int32_t> valid;
  valid.reserve(N - skipped);
  for (std::size_t i = 0; i < N; ++i)
    if (img.point_pixel[i] >= 0) valid.push_back(static_cast<std::int32_t>(i));
  // The closest point wins its pixel (ties: the lower index), the result of writing
  // points in descending range as the reference does, found in one pass without sorting.
  for (std::int32_t i : valid) {
    std::int32_t& winner = img.pixel_point[img.point_pixel[i]];
    if (winner < 0 || depth[i] < depth[winner]) winner = i;
  }

  const float scale = static_cast<float>(sensor_.intensity_scale);
  for (std::size_t px = 0; px < P; ++px) {
    const std::int32_t i = img.pixel_point[px];
    if (i < 0) continue;
    const auto& p = cloud[i];
    const float raw[5] = {depth[i], p.x, p.y, p.z, p.intensity * scale};
    img.range[px] = raw[0];
    img.xyz[px * 3] = p.x;
    img.xyz[px * 3 + 1] = p.y;
    img.xyz[px * 3 + 2] = p.z;
    img.remission[px] = raw[4];
    float* in = &img.input[px * RangeImage::kInputChannels];
    for (int c = 0; c < 5; ++c) in[c] = (raw[c] - norm_.mean[c]) / norm_.std[c];
    in[5] = 1.0f;
  }
  for (std::int32_t i : valid)
    if (img.pixel_point[img.point_pixel[i]] != i) img.lost_points.push_back(i);
  return img;
}

}  // namespace pcl_smac
