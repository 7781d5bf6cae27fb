#include "pcl_smac/core/eval/panoptic_figure.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "pcl_smac/core/io/atomic_file.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/eval/panoptic_render.h"
#include "pcl_smac/core/eval/plot.h"
#include "core/eval/figure_drawing.h"

namespace pcl_smac {
namespace {

using detail::blit;
using detail::drawKey;
using detail::kKeyHeader;
using detail::kKeyRow;

// Layout, pixels.
constexpr int kMargin = 20, kTitleBand = 76, kCaption = 26, kAxisLeft = 72, kAxisBottom = 58, kKeyGap = 36;
const Rgb kInk{0, 0, 0}, kWhite{255, 255, 255}, kWrong{255, 40, 40}, kRight{150, 150, 150}, kNoTruth{60, 60, 60};

// The longest of 1, 2, 5 x 10^k metres not above a quarter of the view's half width.
double scaleBarMetres(float extent) {
  double best = 1;
  for (double decade = 1; decade <= 1000; decade *= 10)
    for (const double m : {1.0, 2.0, 5.0})
      if (m * decade <= extent / 4.0) best = m * decade;
  return best;
}

std::string count(std::size_t n) { return std::to_string(n); }

struct BevView {
  RgbImage pixels;
  std::string caption;
};

void drawBevDecorations(ImageCanvas& canvas, const PixelBox& v, float extent) {
  const double size = v.x1 - v.x0;
  canvas.axes(v.x0, v.y0, v.x1, v.y1, extent, -extent, -extent, extent, "y, to the left of the sensor [m]",
              "x, ahead of the sensor [m]", kInk, 11);
  // Scale bar, bottom left.
  const double metres = scaleBarMetres(extent), px = metres * size / (2.0 * extent);
  const double bx = v.x0 + 24, by = v.y1 - 26;
  canvas.line(bx, by, bx + px, by, kWhite, 3);
  canvas.line(bx, by - 6, bx, by + 6, kWhite, 2);
  canvas.line(bx + px, by - 6, bx + px, by + 6, kWhite, 2);
  char label[32];
  std::snprintf(label, sizeof label, "%g m", metres);
  canvas.text(bx + px / 2, by - 16, label, 12, kWhite, 0.5);
  // Sensor origin.
  const double cx = v.x0 + size / 2, cy = v.y0 + size / 2;
  canvas.line(cx - 9, cy, cx + 9, cy, kWhite, 2);
  canvas.line(cx, cy - 9, cx, cy + 9, kWhite, 2);
  canvas.rectangle(cx - 4, cy - 4, cx + 4, cy + 4, kWhite, 1.5);
  canvas.text(cx + 12, cy + 14, "sensor", 11, kWhite);
}

void drawInstanceOutlines(ImageCanvas& canvas, const PixelBox& v, const Cloud& cloud,
                          const std::vector<std::uint32_t>& labels, float extent) {
  const int size = v.x1 - v.x0;
  std::map<std::uint32_t, PixelBox> boxes;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::uint32_t id = instanceOf(labels[i]);
    if (id == 0 || !std::isfinite(cloud[i].x) || !std::isfinite(cloud[i].y)) continue;
    const BevPixel p = bevPixel(cloud[i].x, cloud[i].y, extent, size);
    if (p.col < 0 || p.col >= size || p.row < 0 || p.row >= size) continue;
    auto it = boxes.find(id);
    if (it == boxes.end()) {
      boxes[id] = {p.col, p.row, p.col + 2, p.row + 2};
    } else {
      PixelBox& b = it->second;
      b.x0 = std::min(b.x0, p.col), b.y0 = std::min(b.y0, p.row);
      b.x1 = std::max(b.x1, p.col + 2), b.y1 = std::max(b.y1, p.row + 2);
    }
  }
  for (const auto& [id, b] : boxes) {
    const Rgb c = instanceColor(id);
    canvas.rectangle(v.x0 + b.x0 - 2, v.y0 + b.y0 - 2, v.x0 + b.x1 + 2, v.y0 + b.y1 + 2, c, 1.5);
    canvas.text(v.x0 + b.x0 - 2, v.y0 + b.y0 - 9, count(id), 10, c);
  }
}

}  // namespace

std::vector<ClassKeyEntry> classKey(const std::vector<std::uint32_t>& labels, const ClassConfig& classes,
                                    const std::vector<std::uint32_t>& truth) {
  if (!truth.empty() && truth.size() != labels.size())
    throw Error("classKey: " + count(truth.size()) + " ground-truth labels for " + count(labels.size()) + " points");
  std::map<std::uint32_t, ClassKeyEntry> by_raw;
  std::map<std::uint32_t, std::set<std::uint32_t>> ids;
  auto entry = [&](std::uint32_t raw) -> ClassKeyEntry& {
    ClassKeyEntry& e = by_raw[raw];
    e.raw = raw, e.name = classes.rawName(raw), e.colour = classes.rawColor(raw);
    return e;
  };
  for (const std::uint32_t l : labels) {
    ++entry(semanticOf(l)).points;
    if (instanceOf(l) > 0) ids[semanticOf(l)].insert(instanceOf(l));
  }
  for (const std::uint32_t l : truth) ++entry(semanticOf(l)).truth_points;
  std::vector<ClassKeyEntry> out;
  for (auto& [raw, e] : by_raw) {
    e.instances = ids.count(raw) ? ids[raw].size() : 0;
    out.push_back(e);
  }
  return out;
}

std::string classKeyCsv(const std::vector<ClassKeyEntry>& key) {
  std::string out = "raw_id,class,r,g,b,points,instances,truth_points\n";
  for (const ClassKeyEntry& e : key)
    out += count(e.raw) + "," + e.name + "," + count(e.colour[0]) + "," + count(e.colour[1]) + "," + count(e.colour[2]) +
           "," + count(e.points) + "," + count(e.instances) + "," + count(e.truth_points) + "\n";
  return out;
}

PanopticFigure renderPanopticFigure(const Cloud& cloud, const std::vector<std::uint32_t>& labels,
                                    const RangeImage& image, const ClassConfig& classes,
                                    const PanopticFigureOptions& options, const std::vector<std::uint32_t>& truth) {
  if (labels.size() != cloud.size())
    throw Error("renderPanopticFigure: " + count(labels.size()) + " labels for " + count(cloud.size()) + " points");
  if (image.point_pixel.size() != cloud.size()) throw Error("renderPanopticFigure: the range image is of another scan");
  const bool with_truth = !truth.empty();
  PanopticFigure fig;
  fig.entries = classKey(labels, classes, truth);
  const int bev = options.bev_size > 0 ? options.bev_size : with_truth ? 640 : 800;
  const float extent = options.extent;

  // The top views.
  std::vector<BevView> views;
  std::size_t instances = 0;
  for (const ClassKeyEntry& e : fig.entries) instances += e.instances;
  views.push_back({renderBevColours(cloud, classColours(labels, classes), extent, bev),
                   "prediction: " + count(cloud.size()) + " points, " + count(instances) + " instances"});
  if (with_truth) {
    views.push_back({renderBevColours(cloud, classColours(truth, classes), extent, bev), "ground truth"});
    std::vector<Rgb> colours(cloud.size());
    std::vector<bool> wrong(cloud.size(), false);
    std::size_t labelled = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const int t = classes.toTrain(semanticOf(truth[i]));
      if (t <= 0) {
        colours[i] = kNoTruth;
        continue;
      }
      ++labelled;
      wrong[i] = classes.toTrain(semanticOf(labels[i])) != t;
      colours[i] = wrong[i] ? kWrong : kRight;
      fig.wrong_points += wrong[i] ? 1 : 0;
    }
    char buf[160];
    std::snprintf(buf, sizeof buf, "wrong class (red): %zu of %zu labelled points (%.1f %%)", fig.wrong_points, labelled,
                  labelled ? 100.0 * static_cast<double>(fig.wrong_points) / static_cast<double>(labelled) : 0.0);
    views.push_back({renderBevColours(cloud, colours, extent, bev, wrong), buf});
  }
  // The range views.
  const int row_scale = std::max(1, 256 / std::max(1, image.height));
  std::vector<BevView> ranges{{renderRangeColours(image, classColours(labels, classes), row_scale), "range view, prediction"}};
  if (with_truth) ranges.push_back({renderRangeColours(image, classColours(truth, classes), row_scale), "range view, ground truth"});

  // Layout.
  const int views_top = kTitleBand + kCaption;
  for (std::size_t k = 0; k < views.size(); ++k) {
    const int x0 = kAxisLeft + static_cast<int>(k) * (bev + kAxisLeft);
    fig.views.push_back({x0, views_top, x0 + bev, views_top + bev});
  }
  const int key_w = with_truth ? 330 : 250;
  const int key_x0 = fig.views.back().x1 + kKeyGap;
  const int row_h = std::max(10, std::min(kKeyRow, (bev - kKeyHeader - 8) / std::max<int>(1, static_cast<int>(fig.entries.size()))));
  fig.key = {key_x0, views_top, key_x0 + key_w, views_top + kKeyHeader + row_h * static_cast<int>(fig.entries.size()) + 8};
  int y = views_top + bev + kAxisBottom;
  std::vector<PixelBox> range_boxes;
  for (const BevView& r : ranges) {
    y += kCaption;
    range_boxes.push_back({kAxisLeft, y, kAxisLeft + r.pixels.width, y + r.pixels.height});
    y += r.pixels.height + kAxisBottom;
  }
  const int width = std::max(fig.key.x1, range_boxes.back().x1) + kMargin;
  fig.image = RgbImage(width, y + kMargin / 2);
  std::fill(fig.image.rgb.begin(), fig.image.rgb.end(), std::uint8_t{255});
  for (std::size_t k = 0; k < views.size(); ++k) blit(fig.image, views[k].pixels, fig.views[k].x0, fig.views[k].y0);
  for (std::size_t k = 0; k < ranges.size(); ++k) blit(fig.image, ranges[k].pixels, range_boxes[k].x0, range_boxes[k].y0);

  {  // text, axes and marks; the canvas hands the pixels back when it closes
    ImageCanvas canvas(fig.image);
    canvas.text(kMargin, 26, options.title, 18, kInk);
    canvas.text(kMargin, 54, options.subtitle, 13, kInk);
    for (std::size_t k = 0; k < views.size(); ++k) {
      canvas.text(fig.views[k].x0, fig.views[k].y0 - 12, views[k].caption, 13, kInk);
      drawBevDecorations(canvas, fig.views[k], extent);
      if (options.instance_outlines && k < 2) drawInstanceOutlines(canvas, fig.views[k], cloud, k == 0 ? labels : truth, extent);
    }
    for (std::size_t k = 0; k < ranges.size(); ++k) {
      const PixelBox& b = range_boxes[k];
      canvas.text(b.x0, b.y0 - 12, ranges[k].caption, 13, kInk);
      canvas.axes(b.x0, b.y0, b.x1, b.y1, 180, -180, image.height, 0, "azimuth [deg] (0 ahead, positive to the left)",
                  "row (beam)", kInk, 11);
    }
    drawKey(canvas, fig.key, fig.entries, with_truth, row_h);
  }
  return fig;
}

void writePanopticFigure(const PanopticFigure& figure, const std::string& png_path, const std::string& key_path) {
  writePng(png_path, figure.image);
  const std::string csv = classKeyCsv(figure.entries);
  writeFileAtomic(key_path, csv.data(), csv.size());
}

}  // namespace pcl_smac
