#pragma once
/// \file image_output.h
/// RGB images for people to look at: range images coloured by depth or by class, written
/// as PNG through PCL's PNG writer (atomically).

#include <cstdint>
#include <string>
#include <vector>

#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/range/range_projection.h"

namespace pcl_smac {

/// An 8-bit RGB image, row-major.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< width * height * 3
  RgbImage() = default;
  RgbImage(int w, int h) : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3, 0) {}
  void set(int x, int y, Rgb c) {
    std::uint8_t* p = &rgb[(static_cast<std::size_t>(y) * width + x) * 3];
    p[0] = c[0];
    p[1] = c[1];
    p[2] = c[2];
  }
};

/// The colour of depth `d` metres in colorizeRange (near = bright; `max_range` and beyond share one).
Rgb depthColour(float d, float max_range = 80.0f);
/// Depth of each pixel through a perceptual colour map (near = bright); empty = black.
RgbImage colorizeRange(const RangeImage& image, float max_range = 80.0f);
/// The raw semantic id of the point in each pixel (the lower 16 bits of its label), -1 where
/// the pixel is empty: colorizeRawLabels' input. Throws pcl_smac::Error when `labels` is not
/// one label per point of the projected scan.
std::vector<int> pixelRawClasses(const RangeImage& image, const std::vector<std::uint32_t>& labels);
/// Class colours (the YAML's color_map) of per-pixel raw semantic ids; -1 = black.
RgbImage colorizeRawLabels(const RangeImage& image, const std::vector<int>& pixel_raw_ids,
                           const ClassConfig& config);
/// Stacks images vertically (widths must match).
RgbImage stackVertically(const std::vector<RgbImage>& images);
/// Scales an image by an integer factor (nearest neighbour), e.g. to make rows visible.
RgbImage scaleRows(const RgbImage& image, int factor);
/// Writes a PNG atomically; throws pcl_smac::Error on failure.
void writePng(const std::string& path, const RgbImage& image);
/// A colour for an instance id, well spread over hues (deterministic).
Rgb instanceColor(std::uint32_t instance);

}  // namespace pcl_smac
