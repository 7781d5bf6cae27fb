#pragma once
/// \file hdbscan.h
/// HDBSCAN (Campello et al.) with the semantics of the `hdbscan` Python package (see
/// docs/clustering.md and EVALUATION.md section 7): core distance = distance to the
/// min_samples-th neighbour not counting the point itself (found with pcl::search::KdTree,
/// i.e. FLANN); mutual reachability max(core_a, core_b, d); its minimum spanning tree
/// (Prim, exact, O(n^2) time and O(n) memory); single linkage; condensed tree with
/// min_cluster_size and lambda = 1 / distance; stability; excess-of-mass selection with the
/// root excluded unless allow_single_cluster (and hdbscan's cluster_selection_epsilon);
/// noise = -1.
/// Distances of 0 (duplicate points) are treated as 1e-12 so lambdas stay finite.

#include <cstddef>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace pcl_smac {

struct HdbscanParams {
  int min_cluster_size = 10;          ///< >= 2. Smallest group that can be a cluster.
  int min_samples = -1;               ///< Neighbours for the core distance; -1 = min_cluster_size.
  bool allow_single_cluster = false;  ///< Whether the root may be selected.
  /// hdbscan's cluster_selection_epsilon: a selected cluster born at a distance below this
  /// is replaced by its nearest ancestor born above it (0 = off, hdbscan's default).
  double cluster_selection_epsilon = 0.0;
};

/// One row of the condensed tree, as hdbscan's `condensed_tree_` (parent, child, lambda,
/// child_size). Points are 0..n-1, clusters n, n+1, ... (n is the root).
struct CondensedTreeRow {
  std::size_t parent;
  std::size_t child;
  double lambda;
  std::size_t child_size;
};

/// The full HDBSCAN result.
struct HdbscanResult {
  std::vector<int> labels;                 ///< Per point: 0..k-1, or -1 for noise.
  std::vector<CondensedTreeRow> condensed_tree;
  std::vector<double> core_distances;
};

/// Clusters the points of `cloud` (xyz; use z = 0 for 2D). Clusters are numbered by the
/// order of their condensed-tree label. Throws pcl_smac::Error for bad parameters.
HdbscanResult hdbscan(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                      const HdbscanParams& params = HdbscanParams());

/// The steps after the minimum spanning tree, exposed for tests: single linkage of the MST
/// `edges` (n-1 of them: a, b, weight), condensing, stability and EOM selection.
struct MstEdge {
  std::size_t a;
  std::size_t b;
  double weight;
};
HdbscanResult hdbscanFromMst(std::size_t n, std::vector<MstEdge> edges, const HdbscanParams& params);

}  // namespace pcl_smac
