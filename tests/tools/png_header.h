#pragma once
// The width and height of a PNG file from its IHDR chunk (for tests of the tools' figures).
#include <cstdint>
#include <fstream>
#include <string>
#include <utility>

namespace pcl_smac_test {

/// {width, height} of the PNG at `path`; {0, 0} when it is not a PNG.
inline std::pair<std::uint32_t, std::uint32_t> pngSize(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char h[24] = {};
  if (!in.read(reinterpret_cast<char*>(h), sizeof h) || h[1] != 'P' || h[2] != 'N' || h[3] != 'G' || h[12] != 'I')
    return {0, 0};
  auto be = [&](int i) {
    return (std::uint32_t{h[i]} << 24) | (std::uint32_t{h[i + 1]} << 16) | (std::uint32_t{h[i + 2]} << 8) | h[i + 3];
  };
  return {be(16), be(20)};
}

}  // namespace pcl_smac_test
