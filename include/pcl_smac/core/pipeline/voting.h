#pragma once
/// \file voting.h
/// Fusion of the semantic and the instance predictions (paper, end of Sec. III-A): every
/// point of an instance takes the instance's majority semantic class, so one object never
/// carries two classes; instances too small to be objects are dissolved first.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pcl_smac {

/// For each instance id > 0, the most frequent class among its points (ties: the lowest
/// class id) is written to all of its points, when it holds at least `min_share` of them
/// (0, the default: always, as the paper; a weaker majority leaves every point its own
/// class). Points of instance 0 keep their class. Throws pcl_smac::Error when the vectors
/// differ in length, a class id is negative or min_share is outside [0, 1].
void majorityVote(std::vector<int>& semantic, const std::vector<std::uint32_t>& instance, double min_share = 0.0);

/// Sets instance 0 on the points of every instance with fewer than `min_points` points and
/// renumbers the rest 1..k by lowest point index. Returns k.
std::size_t removeSmallInstances(std::vector<std::uint32_t>& instance, std::size_t min_points);

}  // namespace pcl_smac
