#pragma once
// Pieces shared by the figures that explain themselves (panoptic_figure, range_figure):
// copying pixels into a figure and drawing a class key (internal to the core library).
#include <algorithm>
#include <string>
#include <vector>

#include "pcl_smac/core/eval/image_output.h"
#include "pcl_smac/core/eval/panoptic_figure.h"
#include "pcl_smac/core/eval/plot.h"

namespace pcl_smac::detail {

/// Height of a key row and of the key's header, pixels.
constexpr int kKeyRow = 22, kKeyHeader = 34;
/// The colour of text and frames.
inline const Rgb kInk{0, 0, 0};

/// Copies `src` into `dst` with its top left corner at (x0, y0); it must fit.
inline void blit(RgbImage& dst, const RgbImage& src, int x0, int y0) {
  for (int y = 0; y < src.height; ++y)
    std::copy_n(src.rgb.begin() + static_cast<std::size_t>(y) * src.width * 3, static_cast<std::size_t>(src.width) * 3,
                dst.rgb.begin() + (static_cast<std::size_t>(y + y0) * dst.width + x0) * 3);
}

/// The class key in box `k`: a header, then per class a swatch, its name and its point count
/// (predicted / truth with `with_truth`), `row_h` pixels a row.
inline void drawKey(ImageCanvas& canvas, const PixelBox& k, const std::vector<ClassKeyEntry>& key, bool with_truth, int row_h) {
  canvas.fill(k.x0, k.y0, k.x1, k.y1, {248, 248, 248});
  canvas.rectangle(k.x0, k.y0, k.x1, k.y1, kInk, 1);
  canvas.text(k.x0 + 10, k.y0 + 18, "class", 13, kInk);
  canvas.text(k.x1 - 10, k.y0 + 18, with_truth ? "points: predicted / truth" : "points", 13, kInk, 1.0);
  for (std::size_t i = 0; i < key.size(); ++i) {
    const double y = k.y0 + kKeyHeader + static_cast<double>(i) * row_h;
    canvas.fill(k.x0 + 10, y, k.x0 + 26, y + std::min(16, row_h - 2), key[i].colour);
    canvas.rectangle(k.x0 + 10, y, k.x0 + 26, y + std::min(16, row_h - 2), kInk, 0.5);
    const double ty = y + std::min(16, row_h - 2) / 2.0;
    canvas.text(k.x0 + 34, ty, key[i].name, 12, kInk);
    canvas.text(k.x1 - 10, ty, with_truth ? std::to_string(key[i].points) + " / " + std::to_string(key[i].truth_points)
                                   : std::to_string(key[i].points),
                12, kInk, 1.0);
  }
}

}  // namespace pcl_smac::detail
