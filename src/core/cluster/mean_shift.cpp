#include "pcl_smac/core/cluster/mean_shift.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <tuple>

#include <pcl/search/kdtree.h>

#include "pcl_smac/core/error.h"

namespace pcl_smac {

std::vector<int> meanShift(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, const MeanShiftParams& params) {
  if (!cloud) throw Error("mean shift: no input cloud");
  if (!(params.bandwidth > 0.0f)) throw Error("mean shift: bandwidth must be positive");
  const std::size_t n = cloud->size();
  if (n == 0) return {};
  const float bw = params.bandwidth;
  pcl::search::KdTree<pcl::PointXYZ> tree;
  tree.setInputCloud(cloud);

  // Bin seeding: one seed per occupied bin, at the bin's centre point (bin * bandwidth).
  std::map<std::tuple<long, long, long>, int> bins;
  for (const auto& p : cloud->points)
    ++bins[{std::lround(p.x / bw), std::lround(p.y / bw), std::lround(p.z / bw)}];
  std::vector<pcl::PointXYZ> seeds;
  for (const auto& [key, count] : bins)
    if (count >= params.min_bin_freq)
      seeds.emplace_back(std::get<0>(key) * bw, std::get<1>(key) * bw, std::get<2>(key) * bw);
  if (seeds.empty())  // as scikit-learn: fall back to every point
    seeds.assign(cloud->points.begin(), cloud->points.end());

  struct Mode {
    pcl::PointXYZ p;
    std::size_t support;
  };
  std::vector<Mode> modes;
  std::vector<int> idx;
  std::vector<float> d2;
  const float stop = 1e-3f * bw;
  for (pcl::PointXYZ m : seeds) {
    std::size_t support = 0;
    for (int it = 0; it < params.max_iterations; ++it) {
      if (tree.radiusSearch(m, bw, idx, d2) == 0) break;
      double sx = 0, sy = 0, sz = 0;
      for (const int j : idx) {
        sx += (*cloud)[j].x;
        sy += (*cloud)[j].y;
        sz += (*cloud)[j].z;
      }
      const pcl::PointXYZ prev = m;
      m = pcl::PointXYZ(static_cast<float>(sx / idx.size()), static_cast<float>(sy / idx.size()),
                        static_cast<float>(sz / idx.size()));
      support = idx.size();
      const float dx = m.x - prev.x, dy = m.y - prev.y, dz = m.z - prev.z;
      if (std::sqrt(dx * dx + dy * dy + dz * dz) <= stop) break;
    }
    if (support > 0) modes.push_back({m, support});
  }
  // Strongest modes first; drop a mode within bandwidth of a stronger kept one.
  std::stable_sort(modes.begin(), modes.end(), [](const Mode& a, const Mode& b) { return a.support > b.support; });
  std::vector<pcl::PointXYZ> kept;
  for (const Mode& m : modes) {
    bool near = false;
    for (const auto& k : kept) {
      const float dx = m.p.x - k.x, dy = m.p.y - k.y, dz = m.p.z - k.z;
      if (dx * dx + dy * dy + dz * dz < bw * bw) {
        near = true;
        break;
      }
    }
    if (!near) kept.push_back(m.p);
  }
  // No mode holds a point (a bandwidth below the coordinates' float resolution): all noise,
  // rather than a search tree over no centres (which PCL refuses with a printed error).
  if (kept.empty()) return std::vector<int>(n, -1);
  // Every point joins its nearest mode.
  pcl::PointCloud<pcl::PointXYZ>::Ptr centres(new pcl::PointCloud<pcl::PointXYZ>);
  centres->points.assign(kept.begin(), kept.end());
  centres->width = static_cast<std::uint32_t>(kept.size());
  centres->height = 1;
  pcl::search::KdTree<pcl::PointXYZ> centre_tree;
  centre_tree.setInputCloud(centres);
  std::vector<int> labels(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    centre_tree.nearestKSearch((*cloud)[i], 1, idx, d2);
    labels[i] = idx.empty() ? 0 : idx[0];
  }
  return labels;
}

}  // namespace pcl_smac
