#include "pcl_smac/core/cluster/instance_backends.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <unordered_map>

#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include "pcl_smac/core/bev/bev_grid.h"
#include "pcl_smac/core/bev/radius_bfs.h"
#include "pcl_smac/core/bev/sma.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/stage_observer.h"

namespace pcl_smac {

void ForegroundPoints::push(float sx, float sy, float x, float y, float z, int train_id, const float* feat) {
  shifted_xy.push_back(sx);
  shifted_xy.push_back(sy);
  xyz.push_back(x);
  xyz.push_back(y);
  xyz.push_back(z);
  semantic.push_back(train_id);
  if (feature_dim > 0) features.insert(features.end(), feat, feat + feature_dim);
}

void ForegroundPoints::validate() const {
  const std::size_t n = semantic.size();
  if (shifted_xy.size() != 2 * n || xyz.size() != 3 * n ||
      features.size() != n * static_cast<std::size_t>(std::max(feature_dim, 0)))
    throw Error("ForegroundPoints: arrays of different lengths (" + std::to_string(n) + " points)");
}

std::vector<std::uint32_t> renumberByFirstIndex(const std::vector<int>& labels) {
  std::vector<std::uint32_t> out(labels.size(), 0);
  std::unordered_map<int, std::uint32_t> map;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] < 0) continue;
    auto [it, inserted] = map.emplace(labels[i], static_cast<std::uint32_t>(map.size() + 1));
    out[i] = it->second;
  }
  return out;
}

std::vector<int> cellMajorityClass(const BevGrid& grid, const std::vector<int>& semantic) {
  std::vector<std::map<int, int>> votes(grid.cellCount());
  for (std::size_t i = 0; i < grid.itemCount(); ++i)
    if (grid.pointCell(i) >= 0) ++votes[static_cast<std::size_t>(grid.pointCell(i))][semantic[i]];
  std::vector<int> majority(grid.cellCount(), -1);
  for (std::size_t c = 0; c < votes.size(); ++c) {
    int best_n = 0;
    for (const auto& [cls, n] : votes[c])  // ascending ids: a tie keeps the smaller
      if (n > best_n) majority[c] = cls, best_n = n;
  }
  return majority;
}

namespace {

// Per cell: the value of its majority class (`majority`, cellMajorityClass) in `by_class`,
// else `fallback`.
template <typename T>
std::vector<T> valuePerCell(const std::vector<int>& majority, T fallback, const std::map<int, T>& by_class) {
  std::vector<T> values(majority.size(), fallback);
  for (std::size_t c = 0; c < majority.size(); ++c) {
    const auto it = by_class.find(majority[c]);
    if (it != by_class.end()) values[c] = it->second;
  }
  return values;
}

}  // namespace

std::vector<float> cellBfsRadii(const BevGrid& grid, const std::vector<int>& semantic, float radius,
                                const std::map<int, float>& by_class) {
  return valuePerCell(cellMajorityClass(grid, semantic), radius, by_class);
}

std::vector<int> cellSmaKernels(const BevGrid& grid, const std::vector<int>& semantic, int kernel,
                                const std::map<int, int>& by_class) {
  return valuePerCell(cellMajorityClass(grid, semantic), kernel, by_class);
}

namespace {

// Cell ids from BFS over per-cell positions (one radius, or one per class by the cells'
// `majority` classes), spread to the points.
std::vector<std::uint32_t> cellsToPoints(const BevGrid& grid, const std::vector<float>& cell_xy, float radius,
                                         const std::vector<int>& majority, const std::map<int, float>& by_class) {
  const std::vector<std::uint32_t> cell_ids =
      by_class.empty() ? radiusBfsComponents(cell_xy, radius)
                       : radiusBfsComponents(cell_xy, valuePerCell(majority, radius, by_class));
  std::vector<int> point_ids(grid.itemCount(), -1);
  for (std::size_t i = 0; i < point_ids.size(); ++i)
    if (grid.pointCell(i) >= 0) point_ids[i] = static_cast<int>(cell_ids[grid.pointCell(i)]);
  return renumberByFirstIndex(point_ids);
}

pcl::PointCloud<pcl::PointXYZ>::Ptr toCloud(const ForegroundPoints& points, bool in_3d) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    (*cloud)[i] = pcl::PointXYZ(points.shifted_xy[2 * i], points.shifted_xy[2 * i + 1],
                                in_3d ? points.xyz[3 * i + 2] : 0.0f);
  return cloud;
}

void checkFinite(const ForegroundPoints& points, const char* who) {
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!std::isfinite(points.shifted_xy[2 * i]) || !std::isfinite(points.shifted_xy[2 * i + 1]) ||
        !std::isfinite(points.xyz[3 * i + 2]))
      throw Error(std::string(who) + ": foreground point " + std::to_string(i) + " is not finite");
}

}  // namespace

std::vector<std::uint32_t> BfsBackend::cluster(const ForegroundPoints& points, const SmaAttention&) const {
  points.validate();
  const BevGrid grid(points.shifted_xy, static_cast<float>(params_.cell_size), {}, 0, params_.max_cells);
  const std::vector<int> majority =
      params_.radius_by_class.empty() ? std::vector<int>() : cellMajorityClass(grid, points.semantic);
  return cellsToPoints(grid, grid.meanPositions(), params_.radius, majority, params_.radius_by_class);
}

std::vector<std::uint32_t> SmacBackend::cluster(const ForegroundPoints& points, const SmaAttention& attention) const {
  points.validate();
  const BfsParams& bfs = params_.bfs;
  const BevGrid grid(points.shifted_xy, static_cast<float>(bfs.cell_size), points.features, points.feature_dim,
                     bfs.max_cells);
  stageDone("bev_grid");
  const std::vector<float> logits =
      attention ? attention(grid.meanFeatureMatrix(), grid.cellCount()) : std::vector<float>();
  stageDone("sma_mlp");
  // The cells' majority classes, once, for the per-class kernels and radii.
  const std::vector<int> majority = params_.kernel_by_class.empty() && bfs.radius_by_class.empty()
                                        ? std::vector<int>()
                                        : cellMajorityClass(grid, points.semantic);
  const std::vector<float> attended =
      params_.kernel_by_class.empty()
          ? sparseMultiDirectionalAttention(grid, logits, SmaParams{params_.kernel_size, bfs.cell_size})
          : sparseMultiDirectionalAttention(grid, logits,
                                            valuePerCell(majority, params_.kernel_size, params_.kernel_by_class));
  stageDone("sma");
  std::vector<std::uint32_t> ids = cellsToPoints(grid, attended, bfs.radius, majority, bfs.radius_by_class);
  stageDone("bfs");
  return ids;
}

std::vector<std::uint32_t> HdbscanBackend::cluster(const ForegroundPoints& points, const SmaAttention&) const {
  points.validate();
  checkFinite(points, "hdbscan");
  if (points.size() == 0) return {};
  return renumberByFirstIndex(hdbscan(toCloud(points, in_3d_), params_).labels);
}

std::vector<std::uint32_t> MeanShiftBackend::cluster(const ForegroundPoints& points, const SmaAttention&) const {
  points.validate();
  checkFinite(points, "meanshift");
  if (points.size() == 0) return {};
  return renumberByFirstIndex(meanShift(toCloud(points, in_3d_), params_));
}

std::vector<std::uint32_t> EuclideanBackend::cluster(const ForegroundPoints& points, const SmaAttention&) const {
  points.validate();
  checkFinite(points, "euclidean");
  if (points.size() == 0) return {};
  const auto cloud = toCloud(points, in_3d_);
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ece;
  ece.setClusterTolerance(tolerance_);
  ece.setMinClusterSize(1);
  ece.setMaxClusterSize(std::numeric_limits<int>::max());
  ece.setSearchMethod(tree);
  ece.setInputCloud(cloud);
  std::vector<pcl::PointIndices> clusters;
  ece.extract(clusters);
  std::vector<int> labels(points.size(), -1);
  for (std::size_t c = 0; c < clusters.size(); ++c)
    for (const int i : clusters[c].indices) labels[i] = static_cast<int>(c);
  return renumberByFirstIndex(labels);
}

std::vector<std::string> instanceBackendNames() { return {"smac", "bfs", "hdbscan", "meanshift", "euclidean"}; }

std::map<std::string, float> InstanceParams::defaultBfsRadiusByClass() {
  return {{"car", 1.0f},        {"truck", 1.5f},        {"other-vehicle", 1.25f}, {"motorcycle", 0.6f},
          {"motorcyclist", 0.6f}, {"bicycle", 0.5f}, {"bicyclist", 0.5f},       {"person", 0.3f}};
}

std::map<std::string, int> InstanceParams::defaultSmaKernelByClass() { return {{"bicycle", 0}}; }

namespace {

// Train id of the thing class `name`; throws naming the key and the thing classes.
int thingClassId(const ClassConfig& classes, const std::string& name, const char* key) {
  int id = -1;
  std::string things;
  for (const int t : classes.thingIds()) {
    if (classes.trainName(t) == name) id = t;
    things += (things.empty() ? "" : ", ") + classes.trainName(t);
  }
  if (id < 0) throw Error(std::string(key) + ": '" + name + "' is not a thing class (thing classes: " + things + ")");
  return id;
}

// The per-class maps of `p` by train id of `classes`; every name must be a thing class
// (checked whichever backend runs, so that a misspelt class is never silently ignored).
struct ResolvedClassMaps {
  std::map<int, float> bfs_radius;
  std::map<int, int> sma_kernel;
};
ResolvedClassMaps resolveClassMaps(const InstanceParams& p, const ClassConfig& classes) {
  ResolvedClassMaps out;
  for (const auto& [name, r] : p.bfs_radius_by_class) out.bfs_radius[thingClassId(classes, name, "bfs_radius_by_class")] = r;
  for (const auto& [name, k] : p.sma_kernel_by_class) out.sma_kernel[thingClassId(classes, name, "sma_kernel_by_class")] = k;
  return out;
}

void checkBevCell(const InstanceParams& p) {
  if (!(p.sma.cell_size > 0.0)) throw Error("instance backend: cell size must be positive");
  if (!(p.bfs_radius > 0.0f)) throw Error("instance backend: BFS radius must be positive");
}

BfsParams bfsParams(const InstanceParams& p, const ClassConfig& classes, const ResolvedClassMaps& maps) {
  checkBevCell(p);
  BfsParams out;
  out.cell_size = p.sma.cell_size;
  out.radius = p.bfs_radius;
  out.max_cells = p.max_bev_cells;
  out.radius_by_class = maps.bfs_radius;
  std::vector<float> radii{p.bfs_radius};
  for (const auto& [id, r] : out.radius_by_class) {
    if (!(r > 0.0f) || !std::isfinite(r))
      throw Error("instance backend: BFS radius of class " + classes.trainName(id) + " must be positive");
    radii.push_back(r);
  }
  for (const float r : radii)
    if (!(r <= kMaxBfsRadiusInCells * p.sma.cell_size))
      throw Error("instance backend: BFS radius " + std::to_string(r) + " m is more than " +
                  std::to_string(static_cast<int>(kMaxBfsRadiusInCells)) + " cells of " +
                  std::to_string(static_cast<float>(p.sma.cell_size)) + " m");
  return out;
}

SmacParams smacParams(const InstanceParams& p, const ClassConfig& classes, const ResolvedClassMaps& maps) {
  SmacParams out;
  out.bfs = bfsParams(p, classes, maps);
  out.kernel_size = p.sma.kernel_size;
  if (p.sma.kernel_size < 1 || p.sma.kernel_size > kMaxSmaKernel)
    throw Error("instance backend: SMA kernel size must be in [1, " + std::to_string(kMaxSmaKernel) + "], got " +
                std::to_string(p.sma.kernel_size));
  out.kernel_by_class = maps.sma_kernel;
  for (const auto& [id, k] : out.kernel_by_class)
    if (k < 0 || k > kMaxSmaKernel)
      throw Error("instance backend: SMA kernel size of class " + classes.trainName(id) + " must be in [0, " +
                  std::to_string(kMaxSmaKernel) + "], got " + std::to_string(k));
  return out;
}

}  // namespace

SmacParams resolveSmacParams(const InstanceParams& p, const ClassConfig& classes) {
  return smacParams(p, classes, resolveClassMaps(p, classes));
}

std::unique_ptr<InstanceBackend> makeInstanceBackend(const InstanceParams& p, const ClassConfig& classes) {
  const ResolvedClassMaps maps = resolveClassMaps(p, classes);
  checkBevCell(p);
  if (p.backend == "smac") return std::make_unique<SmacBackend>(smacParams(p, classes, maps));
  if (p.backend == "bfs") return std::make_unique<BfsBackend>(bfsParams(p, classes, maps));
  if (p.backend == "hdbscan") {
    if (p.hdbscan.min_cluster_size < 2) throw Error("instance backend: HDBSCAN min_cluster_size must be >= 2");
    return std::make_unique<HdbscanBackend>(p.hdbscan, p.cluster_in_3d);
  }
  if (p.backend == "meanshift") {
    // Finite too: PCL's radius search asserts on an infinite radius (found by fuzz_panoptic_params).
    if (!(p.mean_shift.bandwidth > 0.0f) || !std::isfinite(p.mean_shift.bandwidth))
      throw Error("instance backend: mean shift bandwidth must be positive and finite");
    return std::make_unique<MeanShiftBackend>(p.mean_shift, p.cluster_in_3d);
  }
  if (p.backend == "euclidean") {
    if (!(p.euclidean_tolerance > 0.0f) || !std::isfinite(p.euclidean_tolerance))
      throw Error("instance backend: Euclidean tolerance must be positive and finite");
    return std::make_unique<EuclideanBackend>(p.euclidean_tolerance, p.cluster_in_3d);
  }
  std::string known;
  for (const auto& n : instanceBackendNames()) known += (known.empty() ? "" : ", ") + n;
  throw Error("unknown instance backend '" + p.backend + "' (known: " + known + ")");
}

std::vector<std::uint32_t> clusterForeground(const InstanceBackend& backend, const ForegroundPoints& points,
                                             const SmaAttention& attention, bool per_class) {
  points.validate();
  if (!per_class) return backend.cluster(points, attention);
  std::map<int, std::vector<std::size_t>> by_class;
  for (std::size_t i = 0; i < points.size(); ++i) by_class[points.semantic[i]].push_back(i);
  std::vector<int> labels(points.size(), -1);
  int offset = 0;
  for (const auto& [cls, members] : by_class) {
    ForegroundPoints sub;
    sub.feature_dim = points.feature_dim;
    for (const std::size_t i : members)
      sub.push(points.shifted_xy[2 * i], points.shifted_xy[2 * i + 1], points.xyz[3 * i], points.xyz[3 * i + 1],
               points.xyz[3 * i + 2], cls,
               points.feature_dim > 0 ? &points.features[i * points.feature_dim] : nullptr);
    const std::vector<std::uint32_t> ids = backend.cluster(sub, attention);
    std::uint32_t max_id = 0;
    for (std::size_t k = 0; k < members.size(); ++k) {
      if (ids[k] > 0) labels[members[k]] = offset + static_cast<int>(ids[k]);
      max_id = std::max(max_id, ids[k]);
    }
    offset += static_cast<int>(max_id);
  }
  return renumberByFirstIndex(labels);
}

}  // namespace pcl_smac
