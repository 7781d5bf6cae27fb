#pragma once
/// \file plot.h
/// Charts and annotations drawn with PLplot (its cairo memory device for pixels, its SVG
/// device for a twin whose text stays text): line charts with axes, ticks, a legend, a
/// title and optional log scales, and an ImageCanvas that writes text, lines, boxes and
/// axes over an RgbImage. Nothing needs a display. PLplot keeps one global state: draw
/// from one thread at a time (calls are serialised by a lock).

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "pcl_smac/core/eval/image_output.h"

namespace pcl_smac {

/// One line of a chart; non-finite y values (and y <= 0 on a log axis) are gaps.
struct PlotSeries {
  std::string name;  ///< legend entry
  std::vector<double> x, y;
  Rgb colour{0, 0, 0};
  bool markers = false;  ///< a dot at every sample as well as the line
};

/// One panel (axes) of a chart.
struct PlotPanel {
  std::string title, x_label, y_label;
  bool log_y = false;
  double y_min = NAN, y_max = NAN;  ///< NAN: from the data
  std::vector<PlotSeries> series;
};

/// Panels stacked top to bottom under one title.
struct PlotFigure {
  std::string title;
  int width = 1000;
  int panel_height = 380;
  std::vector<PlotPanel> panels;
};

/// The chart as pixels (white background).
RgbImage drawPlot(const PlotFigure& figure);
/// The chart as SVG text (labels, tick values, legend and title as <text> elements).
std::string plotSvg(const PlotFigure& figure);
/// Writes drawPlot() to `png_path` and, unless `svg_path` is empty, plotSvg() to
/// `svg_path`, both atomically. Throws pcl_smac::Error for a figure without panels.
void writePlot(const PlotFigure& figure, const std::string& png_path, const std::string& svg_path);

/// The text of every <text> element of an SVG (character references decoded), in order;
/// what plotSvg() wrote, for tests and checks.
std::vector<std::string> svgTexts(const std::string& svg);

/// Draws over an RgbImage in pixel coordinates (x right, y down) while it lives; the
/// image gets the drawing when the canvas is destroyed. Only one canvas at a time.
class ImageCanvas {
 public:
  explicit ImageCanvas(RgbImage& image);
  ~ImageCanvas();
  ImageCanvas(const ImageCanvas&) = delete;
  ImageCanvas& operator=(const ImageCanvas&) = delete;

  /// Text with its reference point at (x, y): `align` 0 left, 0.5 centre, 1 right;
  /// `height_px` the height of a capital letter.
  void text(double x, double y, const std::string& s, double height_px, Rgb colour, double align = 0.0);
  void line(double x0, double y0, double x1, double y1, Rgb colour, double width = 1.0);
  void rectangle(double x0, double y0, double x1, double y1, Rgb colour, double width = 1.0);
  void fill(double x0, double y0, double x1, double y1, Rgb colour);
  /// A frame with ticks and tick values around the pixel box (x0, y0)-(x1, y1) whose
  /// edges stand for the data values left, right, bottom and top, and axis labels.
  void axes(double x0, double y0, double x1, double y1, double left, double right, double bottom, double top,
            const std::string& x_label, const std::string& y_label, Rgb colour, double height_px);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace pcl_smac
