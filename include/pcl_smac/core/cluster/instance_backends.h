#pragma once
/// \file instance_backends.h
/// One interface for the instance step, and its five backends, all fed the same
/// foreground points (thing pixels shifted by their predicted centre offsets):
///   "smac"      BEV grid -> SMA -> BFS (the paper's SMAC; the default)
///   "bfs"       BEV grid -> BFS on the cell means (the paper's BFS baseline)
///   "hdbscan"   HDBSCAN on the shifted points (pcl::search::KdTree core distances, EOM)
///   "meanshift" flat-kernel mean shift on the shifted points (KD-tree radius queries)
///   "euclidean" pcl::EuclideanClusterExtraction on the shifted points
/// The point backends cluster (shifted x, shifted y, 0), or (shifted x, shifted y, z) with
/// `cluster_in_3d`. Instances are class-agnostic unless `per_class` (majority voting then
/// fixes the class, as in the paper). See docs/clustering.md.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "pcl_smac/core/bev/bev_grid.h"
#include "pcl_smac/core/bev/sma_windows.h"
#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/cluster/hdbscan.h"
#include "pcl_smac/core/cluster/mean_shift.h"

namespace pcl_smac {

/// The input of every backend: n foreground points.
struct ForegroundPoints {
  std::vector<float> shifted_xy;  ///< 2n: x + dx, y + dy (P_s in the paper).
  std::vector<float> xyz;         ///< 3n: original coordinates.
  std::vector<int> semantic;      ///< n train ids (thing classes).
  int feature_dim = 0;            ///< F, width of `features` (0: none).
  std::vector<float> features;    ///< n*F per-point features for SMA's attention.
  std::size_t size() const { return semantic.size(); }
  /// Appends one point (features: F floats or null when feature_dim is 0).
  void push(float sx, float sy, float x, float y, float z, int train_id, const float* feat = nullptr);
  /// Throws pcl_smac::Error when the arrays disagree in length.
  void validate() const;
};

/// SMA's attention MLP: n x F cell features -> n x 5 logits (W, E, N, S, C), as
/// SemanticBackend::smaAttentionLogits. An empty function means equal weights.
using SmaAttention = std::function<std::vector<float>(const std::vector<float>& cell_features, std::size_t n)>;

/// Largest SMA kernel the smac backend accepts (K x K window per cell).
constexpr int kMaxSmaKernel = 63;
/// Largest BFS radius / cell size the smac and bfs backends accept (the BFS looks at
/// (2 ratio + 1)^2 cells around each cell).
constexpr float kMaxBfsRadiusInCells = 64.0f;
/// Default of the most occupied BEV cells: 2^20, 4x the points of an Ouster OS1-128
/// sweep, so a real sweep never reaches it even with every point in its own cell.
constexpr std::size_t kDefaultMaxBevCells = std::size_t{1} << 20;

/// The bfs backend's own parameters; per-class values by train id.
struct BfsParams {
  double cell_size = 0.5;  ///< BEV cell side, metres.
  float radius = 0.75f;    ///< BFS link radius between cell positions, metres.
  /// BFS radius of the cells of a class (train id -> metres; a cell's class is the
  /// majority class of its points), others keep `radius`; two cells are linked within the
  /// smaller of their radii. Empty: one radius, as in the paper.
  std::map<int, float> radius_by_class;
  /// Most occupied BEV cells a scan may produce; more is a pcl_smac::Error naming both
  /// counts, raised when the grid is built. 0 = no limit.
  std::size_t max_cells = kDefaultMaxBevCells;
};

/// The smac backend's own parameters: its grid and BFS, and SMA's kernel.
struct SmacParams {
  BfsParams bfs;        ///< Grid and BFS of the attended cell positions.
  int kernel_size = 7;  ///< SMA kernel size K (sma_windows.h).
  /// SMA kernel size of the cells of a class (train id -> K, 0 = no attention: the cell
  /// keeps its mean position, as in bfs; a cell's class is the majority class of its
  /// points); others keep kernel_size. Empty: one K, as in the paper.
  std::map<int, int> kernel_by_class;
};

/// Every setting of the instance step as a user gives it (params YAML, the facade's
/// setters): `backend` picks the backend, the others are its settings; per-class values are
/// by class name. makeInstanceBackend resolves the names against the class table, once, into
/// the chosen backend's own parameters.
struct InstanceParams {
  std::string backend = "smac";  ///< smac, bfs, hdbscan, meanshift, euclidean.
  SmaParams sma;                 ///< BEV cell (smac, bfs) and SMA kernel K (smac): 0.5 m, 7.
  float bfs_radius = 0.75f;      ///< smac, bfs: BFS link radius between cell positions, metres.
  /// smac, bfs: BFS radius per thing class (class name -> metres), as BfsParams::radius_by_class;
  /// classes not listed use bfs_radius. The default gives every thing class its own radius
  /// (vehicles larger, people smaller; docs/clustering.md, "BFS radius per class"); empty =
  /// the paper's single radius for all.
  std::map<std::string, float> bfs_radius_by_class = defaultBfsRadiusByClass();
  /// smac: SMA kernel size per thing class (class name -> K, 0 = no attention), as
  /// SmacParams::kernel_by_class; classes not listed use sma.kernel_size. The default leaves
  /// bicycles out of SMA (docs/clustering.md, "SMA kernel per class"); empty = the paper's
  /// one K for all.
  std::map<std::string, int> sma_kernel_by_class = defaultSmaKernelByClass();
  /// smac, bfs: most occupied BEV cells a scan may produce (BfsParams::max_cells).
  std::size_t max_bev_cells = kDefaultMaxBevCells;
  /// min_cluster_size 10, min_samples = min_cluster_size, cluster_selection_epsilon 0.3 m
  /// (shifted points of one object nearly coincide; without a floor HDBSCAN splits them
  /// at millimetre scale).
  HdbscanParams hdbscan{10, -1, false, 0.3};
  MeanShiftParams mean_shift;    ///< bandwidth 0.65 m.
  float euclidean_tolerance = 0.5f;  ///< pcl::EuclideanClusterExtraction cluster tolerance, metres.
  bool cluster_in_3d = false;    ///< Point backends: use the original z as third coordinate.
  bool per_class = false;        ///< Cluster each semantic class on its own.

  /// car 1.0, truck 1.5, other-vehicle 1.25, motorcycle 0.6, motorcyclist 0.6, bicycle 0.5,
  /// bicyclist 0.5, person 0.3 (metres).
  static std::map<std::string, float> defaultBfsRadiusByClass();
  /// bicycle 0.
  static std::map<std::string, int> defaultSmaKernelByClass();
};

/// Majority class of the points of every cell of `grid` (`semantic`: the grid's items'
/// train ids; ties: the smaller id; -1 for a cell without points).
std::vector<int> cellMajorityClass(const BevGrid& grid, const std::vector<int>& semantic);

/// BFS radius of every cell of `grid`: that of the majority class of its points (`semantic`:
/// the grid's items' train ids; ties: the smaller id) in `by_class`, else `radius`. What the
/// smac and bfs backends pass to radiusBfsComponents when they have per-class radii.
std::vector<float> cellBfsRadii(const BevGrid& grid, const std::vector<int>& semantic, float radius,
                                const std::map<int, float>& by_class);

/// SMA kernel size of every cell of `grid`: that of its majority class in `by_class`, else
/// `kernel` (what the smac backend passes to sparseMultiDirectionalAttention per cell).
std::vector<int> cellSmaKernels(const BevGrid& grid, const std::vector<int>& semantic, int kernel,
                                const std::map<int, int>& by_class);

/// An instance clustering algorithm.
class InstanceBackend {
 public:
  virtual ~InstanceBackend() = default;
  virtual std::string name() const = 0;
  /// Instance id of every point: 1..k, numbered by each instance's lowest point index;
  /// 0 = noise / none. `attention` is used by SMAC only.
  virtual std::vector<std::uint32_t> cluster(const ForegroundPoints& points,
                                             const SmaAttention& attention = {}) const = 0;
};

/// BFS with radius r on the BEV grid's cell means.
class BfsBackend : public InstanceBackend {
 public:
  explicit BfsBackend(BfsParams params) : params_(std::move(params)) {}
  std::string name() const override { return "bfs"; }
  std::vector<std::uint32_t> cluster(const ForegroundPoints& points, const SmaAttention& attention) const override;

 private:
  BfsParams params_;
};

/// SMAC: BEV grid -> SMA (attended cell positions) -> BFS with radius r.
class SmacBackend : public InstanceBackend {
 public:
  explicit SmacBackend(SmacParams params) : params_(std::move(params)) {}
  std::string name() const override { return "smac"; }
  std::vector<std::uint32_t> cluster(const ForegroundPoints& points, const SmaAttention& attention) const override;

 private:
  SmacParams params_;
};

/// HDBSCAN on the shifted points; noise gets 0.
class HdbscanBackend : public InstanceBackend {
 public:
  HdbscanBackend(HdbscanParams params, bool in_3d) : params_(params), in_3d_(in_3d) {}
  std::string name() const override { return "hdbscan"; }
  std::vector<std::uint32_t> cluster(const ForegroundPoints& points, const SmaAttention& attention) const override;

 private:
  HdbscanParams params_;
  bool in_3d_;
};

/// Flat-kernel mean shift on the shifted points.
class MeanShiftBackend : public InstanceBackend {
 public:
  MeanShiftBackend(MeanShiftParams params, bool in_3d) : params_(params), in_3d_(in_3d) {}
  std::string name() const override { return "meanshift"; }
  std::vector<std::uint32_t> cluster(const ForegroundPoints& points, const SmaAttention& attention) const override;

 private:
  MeanShiftParams params_;
  bool in_3d_;
};

/// pcl::EuclideanClusterExtraction on the shifted points (every cluster kept; the
/// pipeline's min points per instance drops the small ones).
class EuclideanBackend : public InstanceBackend {
 public:
  EuclideanBackend(float tolerance, bool in_3d) : tolerance_(tolerance), in_3d_(in_3d) {}
  std::string name() const override { return "euclidean"; }
  std::vector<std::uint32_t> cluster(const ForegroundPoints& points, const SmaAttention& attention) const override;

 private:
  float tolerance_;
  bool in_3d_;
};

/// The backend named by `params.backend`, with its own parameters resolved from `params`:
/// class names to train ids of `classes`. Throws pcl_smac::Error for an unknown backend
/// (listing the known names), a class name that is not a thing class of `classes`, or a
/// value out of range.
std::unique_ptr<InstanceBackend> makeInstanceBackend(const InstanceParams& params, const ClassConfig& classes);
/// The smac backend's parameters from `params` (names resolved against `classes`), checked
/// as makeInstanceBackend checks them.
SmacParams resolveSmacParams(const InstanceParams& params, const ClassConfig& classes);
/// smac, bfs, hdbscan, meanshift, euclidean.
std::vector<std::string> instanceBackendNames();

/// Runs `backend` on all points, or on each semantic class alone when `per_class`
/// (instance ids stay unique across classes).
std::vector<std::uint32_t> clusterForeground(const InstanceBackend& backend, const ForegroundPoints& points,
                                             const SmaAttention& attention, bool per_class);

/// Renumbers cluster labels (negative = noise) to 1..k by lowest index; noise -> 0.
std::vector<std::uint32_t> renumberByFirstIndex(const std::vector<int>& labels);

}  // namespace pcl_smac
