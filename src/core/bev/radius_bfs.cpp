#include "pcl_smac/core/bev/radius_bfs.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "pcl_smac/core/error.h"

namespace pcl_smac {
namespace {
// Bucket index of a coordinate, clamped to the 32 bits bucketKey keeps: a radius of 1e-30 m
// would put x / radius beyond int64 (undefined in the cast; found by fuzz_panoptic_params).
// Clamping is monotonic and moves indices by at most as much as their neighbours, so
// positions within the radius stay in the same or adjacent buckets.
inline std::int64_t bucketOf(float v, float radius) {
  const double b = std::floor(static_cast<double>(v) / static_cast<double>(radius));
  return static_cast<std::int64_t>(std::clamp(b, -2147483648.0, 2147483647.0));
}

inline std::uint64_t bucketKey(std::int64_t bx, std::int64_t by) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(by) ^ 0x80000000u) << 32) |
         (static_cast<std::uint32_t>(bx) ^ 0x80000000u);
}
}  // namespace

std::vector<std::uint32_t> radiusBfsComponents(const std::vector<float>& xy, float radius) {
  if (!(radius > 0.0f) || !std::isfinite(radius)) throw Error("BFS: radius must be positive");
  return radiusBfsComponents(xy, std::vector<float>(xy.size() / 2, radius));
}

std::vector<std::uint32_t> radiusBfsComponents(const std::vector<float>& xy, const std::vector<float>& radii) {
  const std::size_t n = xy.size() / 2;
  if (radii.size() != n)
    throw Error("BFS: " + std::to_string(radii.size()) + " radii for " + std::to_string(n) + " positions");
  float radius = 0.0f;
  for (const float r : radii) {
    if (!(r > 0.0f) || !std::isfinite(r)) throw Error("BFS: radius must be positive");
    radius = std::max(radius, r);
  }
  std::vector<std::uint32_t> label(n, 0);
  // Buckets of side `radius`: every neighbour of a point is in its 3 x 3 block of buckets.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed;
  keyed.reserve(n);
  std::vector<std::int64_t> bx(n), by(n);
  for (std::size_t i = 0; i < n; ++i) {
    const float x = xy[2 * i], y = xy[2 * i + 1];
    if (!std::isfinite(x) || !std::isfinite(y)) continue;
    bx[i] = bucketOf(x, radius);
    by[i] = bucketOf(y, radius);
    keyed.emplace_back(bucketKey(bx[i], by[i]), static_cast<std::uint32_t>(i));
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<std::uint32_t> queue;
  queue.reserve(n);
  std::uint32_t next = 0;
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (label[seed] != 0 || !std::isfinite(xy[2 * seed]) || !std::isfinite(xy[2 * seed + 1])) continue;
    label[seed] = ++next;
    queue.clear();
    queue.push_back(static_cast<std::uint32_t>(seed));
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const std::uint32_t i = queue[q];
      const float x = xy[2 * i], y = xy[2 * i + 1], ri = radii[i];
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          const std::uint64_t key = bucketKey(bx[i] + dx, by[i] + dy);
          auto it = std::lower_bound(keyed.begin(), keyed.end(), std::make_pair(key, std::uint32_t{0}));
          for (; it != keyed.end() && it->first == key; ++it) {
            const std::uint32_t j = it->second;
            if (label[j] != 0) continue;
            const float ex = xy[2 * j] - x, ey = xy[2 * j + 1] - y;
            const float r = std::min(ri, radii[j]);
            if (ex * ex + ey * ey <= r * r) {
              label[j] = next;
              queue.push_back(j);
            }
          }
        }
    }
  }
  return label;
}

}  // namespace pcl_smac
