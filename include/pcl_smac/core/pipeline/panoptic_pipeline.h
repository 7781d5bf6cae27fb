#pragma once
/// \file panoptic_pipeline.h
/// The whole of SMAC-Seg at inference, as the paper's Fig. 2 (see docs/clustering.md):
///   project -> network (SemanticBackend) -> foreground (thing pixels) shifted by their
///   offsets -> instance backend (SMAC: BEV grid -> SMA -> BFS) -> back to pixels -> every
///   point (KNN or pixel lookup) -> majority voting -> raw labels (raw id | instance << 16).
/// Each stage is a plain function below, testable alone; PanopticPipeline::segment calls
/// them one line per stage. No LibTorch here: the network sits behind SemanticBackend.

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "pcl_smac/core/cluster/instance_backends.h"
#include "pcl_smac/core/cloud.h"
#include "pcl_smac/core/range/knn.h"
#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/range/range_projection.h"
#include "pcl_smac/core/stage_observer.h"
#include "pcl_smac/core/pipeline/semantic_backend.h"

namespace pcl_smac {

/// Every parameter of the pipeline after the network, with the paper's defaults.
struct PanopticParams {
  /// The instance step: backend "smac", cell 0.5 m, K 7, BFS radius 0.75 m, per-class radii
  /// and kernels by class name (resolved against the pipeline's class table when it is built).
  InstanceParams instance;
  std::size_t min_points_per_instance = 5;  ///< Smaller instances are dissolved (instance 0).
  /// Majority voting rewrites an instance's classes only when its majority class holds at
  /// least this share of its points (majorityVote); 0 (default) = always, as the paper.
  double vote_min_share = 0.0;
  bool use_knn = true;                    ///< KNN label transfer (true) or pixel lookup (false).
  /// With use_knn: false (default) = RangeNet++'s vote over every point, which also
  /// smooths the pixel winners' labels; true = only the points that lost their pixel to a
  /// closer point vote (the winners keep their pixel's prediction), much cheaper.
  /// docs/clustering.md has the measured cost and gain of each.
  bool knn_lost_points_only = false;
  KnnParams knn;                          ///< k 5, window 5, sigma 1, cutoff 1 m.

  /// Reads a YAML file; keys (all optional): backend, cell_size, sma_kernel,
  /// sma_kernel_by_class: {class name: K, ...} (sma_kernel without it means that one K for
  /// every class), bfs_radius,
  /// bfs_radius_by_class: {class name: metres, ...} (bfs_radius without it means that one
  /// radius for every class),
  /// min_points_per_instance, vote_min_share, use_knn, knn_lost_points_only, knn: {k, window, sigma, cutoff},
  /// hdbscan: {min_cluster_size, min_samples, allow_single_cluster,
  /// cluster_selection_epsilon},
  /// meanshift: {bandwidth, max_iterations, min_bin_freq}, euclidean_tolerance,
  /// cluster_in_3d, per_class. Unknown keys are an error naming the file and the key.
  static PanopticParams load(const std::string& path);
  /// Same from YAML text; `source` names it in messages. Starts from `base`.
  static PanopticParams parse(const std::string& yaml_text, const std::string& source,
                              const PanopticParams& base);
  static PanopticParams parse(const std::string& yaml_text, const std::string& source);
};

/// Thing pixels of a prediction as the instance backends' input, with their pixels.
struct Foreground {
  ForegroundPoints points;
  std::vector<std::int32_t> pixels;  ///< pixel (row * W + col) of each foreground point.
};

/// Selects the pixels predicted as things and shifts them by their offsets (P_th -> P_s).
Foreground selectForeground(const RangeImage& image, const PixelPrediction& prediction,
                            const ClassConfig& classes);
/// Per-pixel instance ids (H*W, 0 elsewhere) from the foreground points' ids.
std::vector<std::uint32_t> instancesToPixels(const RangeImage& image, const Foreground& foreground,
                                             const std::vector<std::uint32_t>& ids);

/// Semantic class (train id) and instance id of every point.
struct PointLabels {
  std::vector<int> semantic;
  std::vector<std::uint32_t> instance;
};
/// From pixels to every point. With `use_knn`, the RangeNet++ KNN vote runs on the joint
/// (class, instance) label of the pixels, so a point's class and instance always come from
/// the same neighbours, for every point or (`lost_only`) for the points that lost their
/// pixel, the others taking their pixel's labels; without it each point takes its pixel's
/// labels. Skipped (NaN) points get class 0, instance 0.
/// The KNN vote runs on `threads` threads (0 = every core).
PointLabels labelPoints(const RangeImage& image, const Cloud& cloud, const std::vector<int>& pixel_semantic,
                        const std::vector<std::uint32_t>& pixel_instance, bool use_knn, const KnnParams& knn,
                        bool lost_only = false, int threads = 0);
/// SemanticKITTI labels: toRaw(class) | instance << 16. Throws when an id exceeds 16 bits.
std::vector<std::uint32_t> encodeLabels(const PointLabels& labels, const ClassConfig& classes);

/// What one run produced, with the time of each stage (milliseconds).
struct PanopticResult {
  std::vector<std::uint32_t> labels;  ///< per point, raw semantic | instance << 16
  PointLabels points;                 ///< per point, train id and instance id
  std::size_t instance_count = 0;
  std::size_t foreground_pixels = 0;
  double projection_ms = 0, network_ms = 0, instance_ms = 0, labelling_ms = 0;
  double totalMs() const { return projection_ms + network_ms + instance_ms + labelling_ms; }
};

/// The pipeline with its backend, class table and parameters.
class PanopticPipeline {
 public:
  /// `sensor` is the projection; by default the backend's own. Throws pcl_smac::Error for
  /// a null backend or bad parameters.
  PanopticPipeline(std::shared_ptr<SemanticBackend> backend, ClassConfig classes,
                   PanopticParams params);
  PanopticPipeline(std::shared_ptr<SemanticBackend> backend, ClassConfig classes, PanopticParams params,
                   const SensorParams& sensor);

  /// Segments one scan: one label per point, in order.
  PanopticResult segment(const Cloud& cloud) const;
  /// Segments several scans with one SemanticBackend::predictBatch call (same results as
  /// segment() on each; the projection and network times are the batch's, shared).
  std::vector<PanopticResult> segmentBatch(const std::vector<const Cloud*>& clouds) const;
  /// Estimated peak bytes of segmentBatch() for `batch` scans of up to `points` points
  /// each: the backend's estimate plus the range images, predictions and per-point
  /// buffers the pipeline holds at once (see docs/hardening.md, "batch inference").
  std::size_t estimateBatchBytes(std::size_t batch, std::size_t points) const;

  const PanopticParams& params() const { return params_; }
  const ClassConfig& classes() const { return classes_; }
  const SensorParams& sensor() const { return projection_.sensor(); }
  SemanticBackend& backend() const { return *backend_; }
  /// Threads for the network (SemanticBackend::setNumberOfThreads) and the KNN vote;
  /// 0 (default) = every core the process may run on.
  void setNumberOfThreads(int threads);
  int numberOfThreads() const { return threads_; }

  /// Calls `observer` at the end of every stage of segment() and segmentBatch(), on their
  /// thread (core/stage_observer.h has the stage names). Empty: none.
  void setStageObserver(StageObserver observer) { observer_ = std::move(observer); }

 private:
  /// Everything after the network: foreground, clustering, labels, voting (times from t).
  void finish(const Cloud& cloud, const RangeImage& image, const PixelPrediction& prediction, PanopticResult& r,
              std::chrono::steady_clock::time_point& t) const;
  std::shared_ptr<SemanticBackend> backend_;
  ClassConfig classes_;
  PanopticParams params_;
  RangeProjection projection_;
  std::unique_ptr<InstanceBackend> instances_;
  int threads_ = 0;
  StageObserver observer_;
};

}  // namespace pcl_smac
