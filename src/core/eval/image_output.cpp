#include "pcl_smac/core/eval/image_output.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

#include <pcl/io/png_io.h>

#include "pcl_smac/core/io/atomic_file.h"
#include "pcl_smac/core/error.h"

namespace pcl_smac {
namespace {

// A compact approximation of the "turbo" colour map.
Rgb turbo(float t) {
  t = std::clamp(t, 0.0f, 1.0f);
  const float r = 0.1357f + t * (4.5974f - t * (42.3277f - t * (130.5887f - t * (150.5666f - t * 58.1375f))));
  const float g = 0.0914f + t * (2.1856f + t * (4.8052f - t * (14.0195f - t * (4.2109f + t * 2.7747f))));
  const float b = 0.1067f + t * (12.5925f - t * (60.1097f - t * (109.0745f - t * (88.5066f - t * 26.8183f))));
  auto to8 = [](float v) { return static_cast<std::uint8_t>(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f); };
  return {to8(r), to8(g), to8(b)};
}

}  // namespace

Rgb depthColour(float d, float max_range) {
  return turbo(1.0f - std::sqrt(std::clamp(d, 0.0f, max_range) / max_range));
}

RgbImage colorizeRange(const RangeImage& image, float max_range) {
  RgbImage out(image.width, image.height);
  for (int r = 0; r < image.height; ++r)
    for (int c = 0; c < image.width; ++c) {
      const float d = image.range[image.index(r, c)];
      if (d >= 0.0f) out.set(c, r, depthColour(d, max_range));
    }
  return out;
}

std::vector<int> pixelRawClasses(const RangeImage& image, const std::vector<std::uint32_t>& labels) {
  if (labels.size() != image.point_pixel.size())
    throw Error("pixelRawClasses: " + std::to_string(labels.size()) + " labels for a scan of " +
                std::to_string(image.point_pixel.size()) + " points");
  std::vector<int> ids(image.pixelCount(), -1);
  for (std::size_t p = 0; p < ids.size(); ++p)
    if (image.pixel_point[p] >= 0) ids[p] = static_cast<int>(semanticOf(labels[static_cast<std::size_t>(image.pixel_point[p])]));
  return ids;
}

RgbImage colorizeRawLabels(const RangeImage& image, const std::vector<int>& pixel_raw_ids,
                           const ClassConfig& config) {
  if (pixel_raw_ids.size() != image.pixelCount()) throw Error("colorizeRawLabels: size mismatch");
  RgbImage out(image.width, image.height);
  for (int r = 0; r < image.height; ++r)
    for (int c = 0; c < image.width; ++c) {
      const int id = pixel_raw_ids[image.index(r, c)];
      if (id >= 0) out.set(c, r, config.rawColor(static_cast<std::uint32_t>(id)));
    }
  return out;
}

RgbImage stackVertically(const std::vector<RgbImage>& images) {
  if (images.empty()) return {};
  int h = 0;
  for (const auto& im : images) {
    if (im.width != images[0].width) throw Error("stackVertically: widths differ");
    h += im.height;
  }
  RgbImage out(images[0].width, h);
  std::size_t off = 0;
  for (const auto& im : images) {
    std::copy(im.rgb.begin(), im.rgb.end(), out.rgb.begin() + off);
    off += im.rgb.size();
  }
  return out;
}

RgbImage scaleRows(const RgbImage& image, int factor) {
  if (factor <= 1) return image;
  RgbImage out(image.width, image.height * factor);
  const std::size_t row = static_cast<std::size_t>(image.width) * 3;
  for (int y = 0; y < out.height; ++y)
    std::copy_n(image.rgb.begin() + (y / factor) * row, row, out.rgb.begin() + y * row);
  return out;
}

namespace {

// PCL's PNG writer reports nothing when a write fails (full disk, file-size limit), so
// the file is checked instead: a complete PNG ends with the IEND chunk and its CRC.
bool pngComplete(const std::string& path) {
  static const unsigned char kIend[8] = {'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
  std::ifstream in(path, std::ios::binary);
  if (!in.seekg(-8, std::ios::end)) return false;
  unsigned char tail[8];
  return static_cast<bool>(in.read(reinterpret_cast<char*>(tail), 8)) && std::memcmp(tail, kIend, 8) == 0;
}

}  // namespace

void writePng(const std::string& path, const RgbImage& image) {
  if (image.width <= 0 || image.height <= 0) throw fileError(path, "refusing to write an empty image");
  writeViaTemporary(path, [&](const std::string& tmp) {
    pcl::io::saveRgbPNGFile(tmp, image.rgb.data(), image.width, image.height);
    return pngComplete(tmp);
  });
}

Rgb instanceColor(std::uint32_t instance) {
  // Golden-ratio hue steps give neighbouring ids clearly different colours.
  const float h = std::fmod(instance * 0.618033988749895f, 1.0f) * 6.0f;
  const float s = 0.85f, v = 0.95f;
  const int i = static_cast<int>(h);
  const float f = h - i, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  float r, g, b;
  switch (i % 6) {
    case 0: r = v, g = t, b = p; break;
    case 1: r = q, g = v, b = p; break;
    case 2: r = p, g = v, b = t; break;
    case 3: r = p, g = q, b = v; break;
    case 4: r = t, g = p, b = v; break;
    default: r = v, g = p, b = q; break;
  }
  return {static_cast<std::uint8_t>(r * 255), static_cast<std::uint8_t>(g * 255), static_cast<std::uint8_t>(b * 255)};
}

}  // namespace pcl_smac
