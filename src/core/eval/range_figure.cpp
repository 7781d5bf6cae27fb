#include "pcl_smac/core/eval/range_figure.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "pcl_smac/core/io/atomic_file.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/eval/plot.h"
#include "core/eval/figure_drawing.h"

namespace pcl_smac {
namespace {

// Layout, pixels.
constexpr int kMargin = 20, kTitleBand = 50, kCaption = 26, kAxisLeft = 72, kAxisBottom = 58, kKeyGap = 36;
constexpr int kKeyWidth = 250, kDepthKeyHeight = 300;

// Records every text drawn, so that the figure has a text twin.
struct TextRecorder {
  ImageCanvas& canvas;
  std::vector<std::string>& texts;
  void operator()(double x, double y, const std::string& s, double height, double align = 0.0) {
    canvas.text(x, y, s, height, detail::kInk, align);
    texts.push_back(s);
  }
};

// The depth scale: a vertical colour bar from 0 m (top) to the end of the scale (bottom),
// its ticks placed with colorizeRange's square-root mapping.
void drawDepthKey(ImageCanvas& canvas, TextRecorder& text, const PixelBox& k, float max_range) {
  canvas.fill(k.x0, k.y0, k.x1, k.y1, {248, 248, 248});
  canvas.rectangle(k.x0, k.y0, k.x1, k.y1, detail::kInk, 1);
  text(k.x0 + 10, k.y0 + 18, "depth [m]", 13);
  const double bar_x0 = k.x0 + 14, bar_x1 = k.x0 + 44, bar_y0 = k.y0 + 40, bar_y1 = k.y1 - 40;
  const int rows = static_cast<int>(bar_y1 - bar_y0);
  for (int k = 0; k < rows; ++k) {
    const double t = static_cast<double>(k) / (rows - 1);  // sqrt(d / max): 0 m at the top, max at the bottom
    canvas.fill(bar_x0, bar_y0 + k, bar_x1, bar_y0 + k + 1, depthColour(static_cast<float>(t * t) * max_range, max_range));
  }
  canvas.rectangle(bar_x0 - 1, bar_y0 - 1, bar_x1 + 1, bar_y0 + rows + 1, detail::kInk, 0.5);
  for (const double d : {0.0, 5.0, 10.0, 20.0, 40.0, 80.0, 160.0}) {
    if (d > max_range) break;
    const double y = bar_y0 + std::sqrt(d / max_range) * (bar_y1 - bar_y0);
    canvas.line(bar_x1, y, bar_x1 + 6, y, detail::kInk, 1);
    char label[32];
    std::snprintf(label, sizeof label, d == max_range ? ">= %g" : "%g", d);
    text(bar_x1 + 10, y, label, 11);
  }
  text(k.x0 + 10, k.y1 - 18, "black: no return", 11);
}

}  // namespace

RangeFigure renderRangeFigure(const std::vector<RangeFigurePanel>& panels, const RangeFigureOptions& options) {
  if (panels.empty()) throw Error("renderRangeFigure: no panels");
  if (options.row_scale < 1 || options.row_scale > 64) throw Error("renderRangeFigure: row scale must be in 1..64");
  const int width = panels.front().pixels.width, rows = panels.front().pixels.height;
  for (const RangeFigurePanel& p : panels)
    if (p.pixels.width != width || p.pixels.height != rows || width == 0 || rows == 0)
      throw Error("renderRangeFigure: the panels must be non-empty images of one size");

  RangeFigure fig;
  fig.title = {kMargin, 0, kAxisLeft + width, kTitleBand};
  int y = kTitleBand;
  for (std::size_t k = 0; k < panels.size(); ++k) {
    y += kCaption;
    fig.panels.push_back({kAxisLeft, y, kAxisLeft + width, y + rows * options.row_scale});
    y += rows * options.row_scale + kAxisBottom;
  }
  const int key_x0 = kAxisLeft + width + kKeyGap;
  int key_y = kTitleBand + kCaption;
  if (options.depth_key) {
    fig.depth_key = {key_x0, key_y, key_x0 + kKeyWidth, key_y + kDepthKeyHeight};
    key_y = fig.depth_key.y1 + kKeyGap;
  }
  if (!options.classes.empty())
    fig.class_key = {key_x0, key_y, key_x0 + kKeyWidth,
                     key_y + detail::kKeyHeader + detail::kKeyRow * static_cast<int>(options.classes.size()) + 8};
  const int height = std::max(y, std::max(fig.depth_key.y1, fig.class_key.y1) + kMargin);
  fig.image = RgbImage(key_x0 + kKeyWidth + kMargin, height);
  std::fill(fig.image.rgb.begin(), fig.image.rgb.end(), std::uint8_t{255});
  for (std::size_t k = 0; k < panels.size(); ++k)
    detail::blit(fig.image, scaleRows(panels[k].pixels, options.row_scale), fig.panels[k].x0, fig.panels[k].y0);

  {  // text, axes and keys; the canvas hands the pixels back when it closes
    ImageCanvas canvas(fig.image);
    TextRecorder text{canvas, fig.texts};
    text(kMargin, 30, options.title, 18);
    for (std::size_t k = 0; k < panels.size(); ++k) {
      const PixelBox& b = fig.panels[k];
      text(b.x0, b.y0 - 12, panels[k].caption, 13);
      canvas.axes(b.x0, b.y0, b.x1, b.y1, 180, -180, rows, 0, "azimuth [deg] (0 ahead, positive to the left)",
                  "row (beam)", detail::kInk, 11);
      fig.texts.push_back("azimuth [deg] (0 ahead, positive to the left)");
      fig.texts.push_back("row (beam)");
    }
    if (options.depth_key) drawDepthKey(canvas, text, fig.depth_key, options.max_range);
    if (!options.classes.empty()) {
      detail::drawKey(canvas, fig.class_key, options.classes, false, detail::kKeyRow);
      fig.texts.push_back("class");
      fig.texts.push_back("points");
      for (const ClassKeyEntry& e : options.classes) fig.texts.push_back(e.name + " " + std::to_string(e.points));
    }
  }
  return fig;
}

void writeRangeFigure(const RangeFigure& figure, const std::string& png_path, const std::string& text_path) {
  writePng(png_path, figure.image);
  if (text_path.empty()) return;
  std::string all;
  for (const std::string& t : figure.texts) all += t + "\n";
  writeFileAtomic(text_path, all.data(), all.size());
}

}  // namespace pcl_smac
