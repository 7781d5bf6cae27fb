#pragma once
/// \file range_projection.h
/// Spherical range-view projection as RangeNet++ / SalsaNext / CENet do it (see
/// docs/projection.md): the closest point wins a pixel; every pixel keeps the index of
/// its winning point and every point its pixel, so labels go back to all points.

#include <array>
#include <cstdint>
#include <vector>

#include "pcl_smac/core/cloud.h"
#include "pcl_smac/core/range/laser_runs.h"
#include "pcl_smac/core/range/sensor.h"

namespace pcl_smac {

/// Normalisation of the five input channels (range, x, y, z, remission): the means and
/// standard deviations RangeNet++ and SalsaNext use for SemanticKITTI.
struct ChannelNormalization {
  std::array<float, 5> mean{12.12f, 10.88f, 0.23f, -1.04f, 0.21f};
  std::array<float, 5> std{12.32f, 11.47f, 6.91f, 0.86f, 0.16f};
};

/// The projected scan. Images are row-major H x W; `input` is pixel-major (H x W x 6,
/// "channels last"): the 5 normalised channels multiplied by occupancy, then occupancy.
struct RangeImage {
  static constexpr int kInputChannels = 6;
  int height = 0;
  int width = 0;
  std::vector<float> input;             ///< H*W*6, see above.
  std::vector<float> range;             ///< H*W raw range of the winner, -1 when empty.
  std::vector<float> xyz;               ///< H*W*3 raw coordinates of the winner, 0 when empty.
  std::vector<float> remission;         ///< H*W raw remission of the winner, -1 when empty.
  std::vector<std::int32_t> pixel_point;  ///< H*W index of the winning point, -1 when empty.
  std::vector<std::int32_t> point_pixel;  ///< N pixel (row*W+col) of each point, -1 if skipped.
  std::vector<std::int32_t> lost_points;  ///< Valid points that lost their pixel to a closer one.
  std::size_t skipped_points = 0;       ///< NaN / Inf / origin points (no pixel, label 0).
  std::size_t out_of_fov_points = 0;    ///< Points clamped into the border rows.

  std::size_t pixelCount() const { return static_cast<std::size_t>(height) * width; }
  bool occupied(int row, int col) const { return pixel_point[index(row, col)] >= 0; }
  std::size_t index(int row, int col) const {
    return static_cast<std::size_t>(row) * width + col;
  }
};

/// A column window [col0, col0 + width) of a range image, used for training crops.
/// It refers to the image (no copy); `copyInput` extracts just the window.
class RangeImageCrop {
 public:
  /// Throws pcl_smac::Error when the window does not fit in the image.
  RangeImageCrop(const RangeImage& image, int col0, int width);
  int col0() const { return col0_; }
  int width() const { return width_; }
  int height() const { return image_->height; }
  const RangeImage& image() const { return *image_; }
  /// Index into the full image of crop pixel (row, col).
  std::size_t fullIndex(int row, int col) const { return image_->index(row, col0_ + col); }
  /// Copies the window of `input` (H x width x 6, channels last) to `dst`.
  void copyInput(float* dst) const;
  /// Copies a per-pixel H x W image of the full image restricted to the window.
  template <typename T>
  void copyPlane(const std::vector<T>& full, std::size_t channels, T* dst) const {
    for (int r = 0; r < image_->height; ++r)
      for (int c = 0; c < width_; ++c)
        for (std::size_t k = 0; k < channels; ++k)
          dst[(static_cast<std::size_t>(r) * width_ + c) * channels + k] =
              full[fullIndex(r, c) * channels + k];
  }

 private:
  const RangeImage* image_;
  int col0_;
  int width_;
};

/// Projects scans onto a sensor's range image.
class RangeProjection {
 public:
  explicit RangeProjection(SensorParams sensor,
                           ChannelNormalization normalization = ChannelNormalization());
  const SensorParams& sensor() const { return sensor_; }
  const ChannelNormalization& normalization() const { return norm_; }

  /// Projects a cloud. NaN / Inf points and points at the origin are skipped (pixel -1);
  /// out-of-FOV points are clamped into the border rows and counted. Remission is
  /// multiplied by the sensor's intensity_scale. The per-point angles are computed on
  /// `threads` threads (0 = every core); the image is the same for any count.
  RangeImage project(const Cloud& cloud, int threads = 1) const;
  /// The same with the cloud's laser runs given (for rows by laser), for a cloud turned or
  /// mirrored after its runs were found (training augmentation keeps the point order but not
  /// the azimuth at which each run starts). Runs of another count than the sensor's height
  /// leave the rows by elevation.
  RangeImage project(const Cloud& cloud, const std::vector<LaserRun>& runs, int threads = 1) const;
  /// The pixel (row, col) a point falls into by its own elevation, or false when the point is
  /// skipped (rows by laser are applied by project, which sees the whole cloud).
  bool pixelOf(float x, float y, float z, int& row, int& col, bool* out_of_fov = nullptr) const;

 private:
  /// The unclamped row of an elevation (radians).
  int rowOf(float pitch) const;
  /// With rows by laser: moves each laser's projected points to its median's row (kLaserMedian)
  /// or to the laser's rank by median elevation (kLaserRank).
  void assignLaserRows(const Cloud& cloud, const std::vector<LaserRun>& runs, RangeImage& img) const;
  SensorParams sensor_;
  ChannelNormalization norm_;
};

}  // namespace pcl_smac
