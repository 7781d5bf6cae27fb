#pragma once
// A simulated mesh as a sorted list of triangles, to compare scenes triangle by triangle.
#include <algorithm>
#include <array>
#include <vector>

#include "pcl_smac/sim/mesh.h"

namespace pcl_smac_test {

/// A triangle as its nine vertex coordinates and its semantic tag.
using TriangleKey = std::array<float, 10>;

/// Every triangle of `m`, sorted.
inline std::vector<TriangleKey> sortedTriangles(const pcl_smac::sim::TriangleMesh& m) {
  std::vector<TriangleKey> out(m.triangleCount());
  for (std::size_t t = 0; t < out.size(); ++t) {
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t v = m.indices()[3 * t + static_cast<std::size_t>(c)];
      for (int d = 0; d < 3; ++d) out[t][static_cast<std::size_t>(3 * c + d)] = m.vertices()[3 * v + d];
    }
    out[t][9] = static_cast<float>(m.tagOfTriangle(static_cast<std::uint32_t>(t)).semantic);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace pcl_smac_test
