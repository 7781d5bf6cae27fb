#pragma once
/// \file panoptic_render.h
/// Panoptic labels for people to look at: a colour per point (things by instance, stuff
/// and unlabelled things by the class's colour_map entry), a PointXYZRGBL cloud for
/// pcl_viewer, and a PNG with the bird's-eye view and the range view side by side.

#include <cmath>
#include <cstdint>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "pcl_smac/core/eval/image_output.h"
#include "pcl_smac/core/cloud.h"
#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/range/range_projection.h"

namespace pcl_smac {

/// Colour of a panoptic label: instanceColor(instance) for thing points with an instance,
/// else the class colour (colour_map of the raw id; black for unlabelled).
Rgb panopticColor(std::uint32_t label, const ClassConfig& classes);

/// xyz of `cloud`, the colour of each label and the label itself (header and organisation
/// copied). Throws pcl_smac::Error when the sizes differ.
void toColoredCloud(const Cloud& cloud, const std::vector<std::uint32_t>& labels, const ClassConfig& classes,
                    pcl::PointCloud<pcl::PointXYZRGBL>& out);

/// The pixel of a point (x forward, y left, metres) in a top view of `size` x `size`
/// pixels covering [-extent, extent] in x (up) and y (left), the sensor in the middle.
struct BevPixel {
  int col, row;
};
inline BevPixel bevPixel(float x, float y, float extent, int size) {
  const float scale = static_cast<float>(size) / (2.0f * extent);
  return {static_cast<int>(std::floor((extent - y) * scale)), static_cast<int>(std::floor((extent - x) * scale))};
}

/// Per point: panopticColor() of its label / the colour of its class alone (colour_map).
std::vector<Rgb> panopticColours(const std::vector<std::uint32_t>& labels, const ClassConfig& classes);
std::vector<Rgb> classColours(const std::vector<std::uint32_t>& labels, const ClassConfig& classes);

/// Top view of the points in the given colours (see bevPixel), on a dark background,
/// higher points drawn last; points flagged in `on_top` (empty: none) after all others.
RgbImage renderBevColours(const Cloud& cloud, const std::vector<Rgb>& colours, float extent, int size,
                          const std::vector<bool>& on_top = {});

/// Top view of the labelled points: `size` x `size` pixels covering [-extent, extent]
/// metres in x (up) and y (left), the sensor in the middle; higher points drawn last.
RgbImage renderBev(const Cloud& cloud, const std::vector<std::uint32_t>& labels, const ClassConfig& classes,
                   float extent = 50.0f, int size = 1024);

/// The range image of the points in the given colours (each pixel its winning point's),
/// rows repeated `row_scale` times.
RgbImage renderRangeColours(const RangeImage& image, const std::vector<Rgb>& colours, int row_scale);

/// The range image of the labelled points (each pixel the colour of its winning point),
/// rows repeated `row_scale` times so that 64 beams stay visible.
RgbImage renderRangeView(const RangeImage& image, const std::vector<std::uint32_t>& labels,
                         const ClassConfig& classes, int row_scale = 4);

/// `left` and `right` next to each other (a 16-pixel dark gap), vertically centred.
RgbImage sideBySide(const RgbImage& left, const RgbImage& right);

}  // namespace pcl_smac
