#pragma once
/// \file panoptic_figure.h
/// A labelled scan as a figure that explains itself: a title, the bird's-eye view in
/// SemanticKITTI class colours with metre axes, a scale bar, the sensor origin and
/// optional instance outlines with ids, a class key with the classes present and their
/// point counts, and the range view with row and azimuth axes. With ground truth: the
/// prediction, the truth and the wrongly classified points side by side.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "pcl_smac/core/eval/image_output.h"
#include "pcl_smac/core/cloud.h"
#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/range/range_projection.h"

namespace pcl_smac {

/// One row of the class key: a raw SemanticKITTI class present in the prediction (or the
/// truth), its colour and its point counts.
struct ClassKeyEntry {
  std::uint32_t raw = 0;
  std::string name;
  Rgb colour{0, 0, 0};
  std::size_t points = 0;        ///< predicted points of the class
  std::size_t instances = 0;     ///< distinct instance ids among them
  std::size_t truth_points = 0;  ///< ground-truth points of the class (0 without truth)
};

/// The classes present in `labels` (and in `truth` when it is not empty), ordered by raw
/// id, with their counts. Throws pcl_smac::Error when `truth` is neither empty nor of the
/// same size.
std::vector<ClassKeyEntry> classKey(const std::vector<std::uint32_t>& labels, const ClassConfig& classes,
                                    const std::vector<std::uint32_t>& truth = {});

/// The key as CSV: `raw_id,class,r,g,b,points,instances,truth_points`, one line per entry.
std::string classKeyCsv(const std::vector<ClassKeyEntry>& key);

/// What goes into the figure besides the points.
struct PanopticFigureOptions {
  std::string title;     ///< first line, e.g. the scan's file name
  std::string subtitle;  ///< second line, e.g. the model and the time per stage
  bool instance_outlines = false;  ///< a box and the id around every instance in the top view
  float extent = 50.0f;  ///< the top view covers [-extent, extent] metres around the sensor
  int bev_size = 0;      ///< top-view pixels per side; 0: 800 alone, 640 next to the truth
};

/// A pixel box of the figure, (x0, y0) inclusive to (x1, y1) exclusive.
struct PixelBox {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

/// The figure and where its parts are.
struct PanopticFigure {
  RgbImage image;
  PixelBox key;                 ///< the class key
  std::vector<PixelBox> views;  ///< top views: prediction (, truth, wrong class)
  std::vector<ClassKeyEntry> entries;
  std::size_t wrong_points = 0;  ///< labelled points whose predicted class differs from the truth
};

/// Draws the figure of one labelled scan; `image` is the scan's range projection, `truth`
/// its ground truth (empty: none). Throws pcl_smac::Error when sizes disagree.
PanopticFigure renderPanopticFigure(const Cloud& cloud, const std::vector<std::uint32_t>& labels,
                                    const RangeImage& image, const ClassConfig& classes,
                                    const PanopticFigureOptions& options,
                                    const std::vector<std::uint32_t>& truth = {});

/// Writes the figure as PNG to `png_path` and its key as CSV (classKeyCsv) to `key_path`.
void writePanopticFigure(const PanopticFigure& figure, const std::string& png_path, const std::string& key_path);

}  // namespace pcl_smac
