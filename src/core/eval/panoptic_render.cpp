#include "pcl_smac/core/eval/panoptic_render.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "pcl_smac/core/error.h"

namespace pcl_smac {

Rgb panopticColor(std::uint32_t label, const ClassConfig& classes) {
  const std::uint32_t raw = semanticOf(label);
  const int train = classes.toTrain(raw);
  if (instanceOf(label) > 0 && train > 0 && classes.isThing(train)) return instanceColor(instanceOf(label));
  return classes.rawColor(raw);
}

void toColoredCloud(const Cloud& cloud, const std::vector<std::uint32_t>& labels, const ClassConfig& classes,
                    pcl::PointCloud<pcl::PointXYZRGBL>& out) {
  if (labels.size() != cloud.size())
    throw Error("toColoredCloud: " + std::to_string(labels.size()) + " labels for " + std::to_string(cloud.size()) +
                " points");
  out.clear();
  out.resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    auto& q = out[i];
    q.x = cloud[i].x;
    q.y = cloud[i].y;
    q.z = cloud[i].z;
    const Rgb c = panopticColor(labels[i], classes);
    q.r = c[0];
    q.g = c[1];
    q.b = c[2];
    q.a = 255;
    q.label = labels[i];
  }
  out.header = cloud.header;
  out.width = cloud.width;
  out.height = cloud.height;
  out.is_dense = cloud.is_dense;
}

RgbImage renderBevColours(const Cloud& cloud, const std::vector<Rgb>& colours, float extent, int size,
                          const std::vector<bool>& on_top) {
  if (colours.size() != cloud.size()) throw Error("renderBev: one colour per point expected");
  if (!on_top.empty() && on_top.size() != cloud.size()) throw Error("renderBev: one on-top flag per point expected");
  if (!(extent > 0) || size < 2) throw Error("renderBev: bad extent or size");
  RgbImage img(size, size);
  std::fill(img.rgb.begin(), img.rgb.end(), std::uint8_t{24});
  std::vector<std::size_t> order(cloud.size());
  std::iota(order.begin(), order.end(), 0);
  const auto top = [&](std::size_t i) { return !on_top.empty() && on_top[i]; };
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return top(a) != top(b) ? top(b) : cloud[a].z < cloud[b].z;
  });
  for (const std::size_t i : order) {
    const auto& p = cloud[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    const BevPixel px = bevPixel(p.x, p.y, extent, size);
    if (px.col < 0 || px.col >= size || px.row < 0 || px.row >= size) continue;
    for (int dr = 0; dr < 2 && px.row + dr < size; ++dr)  // 2 x 2 dots stay visible when scaled down
      for (int dc = 0; dc < 2 && px.col + dc < size; ++dc) img.set(px.col + dc, px.row + dr, colours[i]);
  }
  return img;
}

std::vector<Rgb> panopticColours(const std::vector<std::uint32_t>& labels, const ClassConfig& classes) {
  std::vector<Rgb> colours(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) colours[i] = panopticColor(labels[i], classes);
  return colours;
}

std::vector<Rgb> classColours(const std::vector<std::uint32_t>& labels, const ClassConfig& classes) {
  std::vector<Rgb> colours(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) colours[i] = classes.rawColor(semanticOf(labels[i]));
  return colours;
}

RgbImage renderBev(const Cloud& cloud, const std::vector<std::uint32_t>& labels, const ClassConfig& classes,
                   float extent, int size) {
  if (labels.size() != cloud.size()) throw Error("renderBev: one label per point expected");
  return renderBevColours(cloud, panopticColours(labels, classes), extent, size);
}

RgbImage renderRangeColours(const RangeImage& image, const std::vector<Rgb>& colours, int row_scale) {
  if (colours.size() != image.point_pixel.size()) throw Error("renderRangeView: one label per point expected");
  RgbImage img(image.width, image.height);
  for (int r = 0; r < image.height; ++r)
    for (int c = 0; c < image.width; ++c) {
      const std::int32_t i = image.pixel_point[image.index(r, c)];
      if (i >= 0) img.set(c, r, colours[i]);
    }
  return scaleRows(img, row_scale);
}

RgbImage renderRangeView(const RangeImage& image, const std::vector<std::uint32_t>& labels,
                         const ClassConfig& classes, int row_scale) {
  return renderRangeColours(image, panopticColours(labels, classes), row_scale);
}

RgbImage sideBySide(const RgbImage& left, const RgbImage& right) {
  const int gap = 16;
  RgbImage out(left.width + gap + right.width, std::max(left.height, right.height));
  std::fill(out.rgb.begin(), out.rgb.end(), std::uint8_t{8});
  auto blit = [&](const RgbImage& im, int x0) {
    const int y0 = (out.height - im.height) / 2;
    for (int y = 0; y < im.height; ++y)
      std::copy_n(im.rgb.begin() + static_cast<std::size_t>(y) * im.width * 3, static_cast<std::size_t>(im.width) * 3,
                  out.rgb.begin() + (static_cast<std::size_t>(y + y0) * out.width + x0) * 3);
  };
  blit(left, 0);
  blit(right, left.width + gap);
  return out;
}

}  // namespace pcl_smac
