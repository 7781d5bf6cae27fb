#pragma once
/// \file remission_texture.h
/// A smooth random field over world space: the slow variation of a surface's reflectivity
/// (wear, stains, patches, joints) that makes neighbouring returns of real roads, sidewalks
/// and facades alike, where per-return noise alone makes them speckled.

#include <cstdint>

#include <Eigen/Core>

namespace pcl_smac::sim::detail {

/// Value noise of about zero mean and unit variance at `p` (metres): Gaussian values on a
/// cubic lattice of spacing `scale`, blended with smoothstep weights, plus a second octave
/// at 0.4 x the spacing with half the amplitude. Deterministic in (`p`, `scale`, `seed`).
float remissionTexture(const Eigen::Vector3f& p, float scale, std::uint64_t seed);

}  // namespace pcl_smac::sim::detail
