#pragma once
/// \file radius_bfs.h
/// Breadth-first search clustering with a radius (the paper's BFS step): two 2D positions
/// are linked when they are at most `radius` apart; clusters are the connected components.
/// Neighbours come from a sparse bucket grid of side `radius` (3 x 3 buckets per query),
/// so the cost is linear in the number of positions for well-spread inputs.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pcl_smac {

/// Component of every position (`xy`: 2n floats): 1..k numbered in order of each
/// component's lowest index; non-finite positions get 0. Throws pcl_smac::Error when
/// radius is not positive.
std::vector<std::uint32_t> radiusBfsComponents(const std::vector<float>& xy, float radius);

/// Same with a radius per position (`radii`: n values): positions i and j are linked when
/// they are at most min(radii[i], radii[j]) apart, so an object type with a small radius
/// (people, bicycles in a rack) is not joined to its neighbours by a large one (cars).
/// Buckets are of the largest radius. Throws pcl_smac::Error when the sizes differ or a
/// radius is not positive.
std::vector<std::uint32_t> radiusBfsComponents(const std::vector<float>& xy, const std::vector<float>& radii);

}  // namespace pcl_smac
