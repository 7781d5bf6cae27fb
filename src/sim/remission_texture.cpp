#include "remission_texture.h"

#include <cmath>

#include "pcl_smac/sim/random.h"

namespace pcl_smac::sim::detail {
namespace {

// Value of lattice node (i, j, k): zero mean, unit variance, close to normal (the sum of four
// 16-bit uniforms of one hash, centred and scaled; no transcendental per node).
float nodeValue(std::int64_t i, std::int64_t j, std::int64_t k, std::uint64_t seed) {
  const std::uint64_t h = mix64(seed ^ mix64(static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ull ^
                                             mix64(static_cast<std::uint64_t>(j) * 0xC2B2AE3D27D4EB4Full ^
                                                   static_cast<std::uint64_t>(k) * 0x165667B19E3779F9ull)));
  const float sum = static_cast<float>((h & 0xFFFFu) + ((h >> 16) & 0xFFFFu) + ((h >> 32) & 0xFFFFu) + (h >> 48));
  constexpr float kScale = 1.0f / 65536.0f;
  constexpr float kInvStd = 1.7320508f;  // 1 / sqrt(4 / 12)
  return (sum * kScale - 2.0f) * kInvStd;
}

float smooth(float t) { return t * t * (3.0f - 2.0f * t); }

float octave(const Eigen::Vector3f& p, float scale, std::uint64_t seed) {
  const Eigen::Vector3f q = p / scale;
  const float fx = std::floor(q.x()), fy = std::floor(q.y()), fz = std::floor(q.z());
  const auto i = static_cast<std::int64_t>(fx), j = static_cast<std::int64_t>(fy), k = static_cast<std::int64_t>(fz);
  const float u = smooth(q.x() - fx), v = smooth(q.y() - fy), w = smooth(q.z() - fz);
  float acc = 0.0f, weight2 = 0.0f;
  for (int c = 0; c < 8; ++c) {
    const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
    const float wt = (dx ? u : 1.0f - u) * (dy ? v : 1.0f - v) * (dz ? w : 1.0f - w);
    if (wt == 0.0f) continue;  // on a lattice plane (a height field at z = 0): half the hashes
    acc += wt * nodeValue(i + dx, j + dy, k + dz, seed);
    weight2 += wt * wt;
  }
  // Divided by the weights' norm, the blend of independent unit normals has unit variance
  // everywhere (not only on the nodes), so the field's strength does not follow the lattice.
  return acc / std::sqrt(weight2);
}

}  // namespace

float remissionTexture(const Eigen::Vector3f& p, float scale, std::uint64_t seed) {
  constexpr float kSecond = 0.5f;
  const float a = octave(p, scale, seed);
  const float b = octave(p, 0.4f * scale, mix64(seed + 0x7E47u));
  return (a + kSecond * b) / std::sqrt(1.0f + kSecond * kSecond);
}

}  // namespace pcl_smac::sim::detail
