#pragma once
/// \file mean_shift.h
/// Mean shift with a flat kernel (Comaniciu & Meer), as scikit-learn's MeanShift with
/// bin seeding: seeds on a grid of side `bandwidth` (bins holding >= min_bin_freq points),
/// each seed moved to the mean of the points within `bandwidth` (pcl::search::KdTree radius
/// queries) until it moves less than 1e-3 * bandwidth; modes sorted by how many points
/// they hold and merged when closer than `bandwidth`; every point joins its nearest mode.

#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace pcl_smac {

struct MeanShiftParams {
  float bandwidth = 0.65f;   ///< Flat kernel radius, metres (DS-Net's final mean shift).
  int max_iterations = 300;  ///< Per seed (scikit-learn's default).
  int min_bin_freq = 1;      ///< Seeds only from bins with at least this many points.
};

/// Cluster of every point, 0..k-1 (modes by decreasing support); -1 (noise) for every
/// point when no mode holds a point. Empty input gives an empty result. Throws pcl_smac::Error for a non-positive bandwidth.
std::vector<int> meanShift(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                           const MeanShiftParams& params = MeanShiftParams());

}  // namespace pcl_smac
