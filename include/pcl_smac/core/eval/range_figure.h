#pragma once
/// \file range_figure.h
/// Range images as a figure that explains itself: a title, each image under its caption
/// with azimuth and row axes, and a key on the right: the depth colour scale in metres and,
/// when given, the classes present with their point counts. Every text drawn is also kept,
/// in order, as the figure's text twin (for readers without the image, and for tests).
#include <string>
#include <vector>

#include "pcl_smac/core/eval/image_output.h"
#include "pcl_smac/core/eval/panoptic_figure.h"

namespace pcl_smac {

/// One range image of the figure and the caption above it.
struct RangeFigurePanel {
  std::string caption;
  RgbImage pixels;  ///< one pixel per image cell: image width x image rows
};

/// What goes into the figure besides the images.
struct RangeFigureOptions {
  std::string title;
  int row_scale = 4;                   ///< each image row is drawn this many pixels tall (1..64)
  bool depth_key = true;               ///< the depth colour scale (colorizeRange's colours)
  float max_range = 80.0f;             ///< where that scale ends, metres
  std::vector<ClassKeyEntry> classes;  ///< the class key (empty: none)
};

/// The figure and where its parts are.
struct RangeFigure {
  RgbImage image;
  PixelBox title;
  std::vector<PixelBox> panels;
  PixelBox depth_key, class_key;   ///< empty boxes when left out
  std::vector<std::string> texts;  ///< every text drawn, in order
};

/// Draws the figure. Throws pcl_smac::Error without panels, for panels of different widths
/// or an empty one, or for a row scale outside 1..64.
RangeFigure renderRangeFigure(const std::vector<RangeFigurePanel>& panels, const RangeFigureOptions& options);

/// Writes the figure as PNG to `png_path` and, unless `text_path` is empty, its texts one per
/// line to `text_path`, both atomically.
void writeRangeFigure(const RangeFigure& figure, const std::string& png_path, const std::string& text_path);

}  // namespace pcl_smac
