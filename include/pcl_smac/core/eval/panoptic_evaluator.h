#pragma once
/// \file panoptic_evaluator.h
/// Panoptic quality (PQ, SQ, RQ, PQ-dagger) and semantic IoU, with the figures of the
/// SemanticKITTI reference (semantic-kitti-api `evaluate_panoptic.py` + `eval_np.py`),
/// accumulated scan by scan in constant memory. See docs/evaluation.md.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pcl_smac/core/error.h"
#include "pcl_smac/core/cloud.h"
#include "pcl_smac/core/class_config.h"

namespace pcl_smac {

/// What addScan() does with a raw semantic id that is not in the configuration's
/// `learning_map`.
enum class UnknownRawIds {
  Error,              ///< throw pcl_smac::Error naming the id (default).
  MapToUnlabeled,     ///< treat the point as train id 0, as the reference does for ids < 359.
};

/// Thrown by PanopticEvaluator::addScan() for a raw semantic id outside learning_map
/// (with UnknownRawIds::Error), so callers can add a hint of their own.
class UnknownRawIdError : public Error {
 public:
  using Error::Error;
};

namespace detail {
/// An exact sum of IoUs of true positives. Every such IoU lies in (0.5, 1], where a double
/// is an integer multiple of 2^-53, so it is added exactly as that integer (in 128 bits).
/// The sum is thus independent of the order of scans, threads and merges; it becomes a
/// double only at read-out.
struct ExactIouSum {
  std::uint64_t hi = 0, lo = 0;  ///< the sum in units of 2^-53
  void add(double iou);           ///< requires 0.5 < iou <= 1
  void add(const ExactIouSum& other);
  double value() const;
};
}  // namespace detail

/// Settings of a PanopticEvaluator.
struct PanopticEvaluatorOptions {
  /// Unmatched segments smaller than this are neither FP nor FN (true positives need
  /// no minimum). 50 for SemanticKITTI (the reference's default), 15 for nuScenes.
  int min_points = 50;
  UnknownRawIds unknown_raw_ids = UnknownRawIds::Error;
};

/// Scores of one train class.
struct ClassScores {
  int train_id = 0;
  std::string name;
  bool is_thing = false;
  double pq = 0, sq = 0, rq = 0;  ///< panoptic quality and its factors (fractions)
  double iou = 0;                 ///< semantic IoU
  long long tp = 0, fp = 0, fn = 0;          ///< panoptic segment counts
  double iou_sum = 0;                         ///< sum of the IoUs of the true positives
  long long sem_tp = 0, sem_fp = 0, sem_fn = 0;  ///< point counts behind `iou`
};

/// Scores of a split: per class and the means the reference reports. Means are plain
/// averages over the classes (a class without any segment scores 0 and still counts).
struct PanopticResults {
  std::vector<ClassScores> classes;  ///< every non-ignored train id, in train-id order
  double pq = 0, sq = 0, rq = 0;     ///< means over all non-ignored classes
  double pq_dagger = 0;   ///< mean of (PQ of every thing class) and (IoU of every stuff class)
  double miou = 0;        ///< mean semantic IoU over all non-ignored classes
  double pq_things = 0, sq_things = 0, rq_things = 0, miou_things = 0;
  double pq_stuff = 0, sq_stuff = 0, rq_stuff = 0, miou_stuff = 0;
  long long scans = 0;    ///< scans accumulated
  long long points = 0;   ///< points accumulated (including ignored ground truth)
  int min_points = 0;

  /// Scores of a train id; throws pcl_smac::Error when it is ignored or unknown.
  const ClassScores& byTrainId(int train_id) const;
  /// Scores of a class by its name (e.g. "car"); throws when absent.
  const ClassScores& byName(const std::string& name) const;
};

/// Accumulates the panoptic and semantic statistics of the reference evaluator:
///  - semantic ids go through learning_map; a segment is (train class, full 32-bit label);
///  - points whose ground-truth class is ignored are dropped from the panoptic part;
///  - per class, a (prediction, ground truth) segment pair with IoU > 0.5 is a true
///    positive; unmatched segments with at least min_points points are FP / FN;
///  - the confusion matrix conf[pred][gt] over all points gives the semantic IoU, with
///    the columns of ignored ground-truth classes zeroed at read-out.
/// Memory stays constant in the number of scans (confusion matrix and per-class counts,
/// plus scratch tables sized by the largest scan). One evaluator is not safe to feed from
/// several threads at once: give each thread its own and merge() them.
class PanopticEvaluator {
 public:
  explicit PanopticEvaluator(const ClassConfig& config,
                             PanopticEvaluatorOptions options = PanopticEvaluatorOptions());
  ~PanopticEvaluator();
  PanopticEvaluator(const PanopticEvaluator& other);
  PanopticEvaluator& operator=(const PanopticEvaluator& other);
  PanopticEvaluator(PanopticEvaluator&&) noexcept;
  PanopticEvaluator& operator=(PanopticEvaluator&&) noexcept;

  /// Adds one scan of raw SemanticKITTI labels (semantic id in the low 16 bits, instance
  /// in the high 16). Throws pcl_smac::Error when the sizes differ or (unless configured
  /// otherwise) a raw id is not in learning_map; `pred_name` and `gt_name` name the two
  /// inputs in those messages (file paths, typically). On error nothing is accumulated.
  void addScan(const std::vector<std::uint32_t>& pred_labels,
               const std::vector<std::uint32_t>& gt_labels,
               const std::string& pred_name = "prediction",
               const std::string& gt_name = "ground truth");
  /// Pointer form of addScan() for `count` labels each.
  void addScan(const std::uint32_t* pred_labels, const std::uint32_t* gt_labels, std::size_t count,
               const std::string& pred_name = "prediction",
               const std::string& gt_name = "ground truth");

  /// addScan() on the `label` fields of two PointXYZL clouds of the same points (e.g. the
  /// output of pcl::SMACPanopticSegmentation against a labelled cloud).
  void addScan(const LabelCloud& pred_cloud, const LabelCloud& gt_cloud,
               const std::string& pred_name = "prediction",
               const std::string& gt_name = "ground truth");

  /// Adds one scan given already as train ids and instance ids (the form of the
  /// reference's `addBatch`); a segment is then (train class, instance id). Throws when
  /// the sizes differ or a class is outside [0, numClasses).
  void addTrainScan(const std::vector<int>& pred_class, const std::vector<std::uint32_t>& pred_instance,
                    const std::vector<int>& gt_class, const std::vector<std::uint32_t>& gt_instance);

  /// Adds the statistics of another evaluator of the same class set and min_points
  /// (throws otherwise). Everything adds exactly (IoU sums included), so the result does
  /// not depend on how scans were spread over evaluators.
  void merge(const PanopticEvaluator& other);
  /// Forgets every scan.
  void reset();

  /// The scores of everything added so far.
  PanopticResults results() const;

  long long scanCount() const { return scans_; }
  int numClasses() const { return num_classes_; }
  const PanopticEvaluatorOptions& options() const { return options_; }
  /// The accumulated confusion matrix, conf[pred * numClasses() + gt], ignored columns kept.
  const std::vector<long long>& confusion() const { return conf_; }

 private:
  struct Scratch;
  template <typename Source>
  void accumulate(const Source& source, std::size_t count);

  PanopticEvaluatorOptions options_;
  int num_classes_ = 0;
  std::vector<char> ignored_, thing_;
  std::vector<std::string> names_;
  std::string config_source_;
  std::vector<std::int16_t> raw_to_train_;  // 65536 entries, -1 when unknown
  std::vector<long long> conf_;
  std::vector<long long> tp_, fp_, fn_;
  std::vector<detail::ExactIouSum> iou_sum_;
  long long scans_ = 0, points_ = 0;
  std::unique_ptr<Scratch> scratch_;
};

/// Evaluates a single pair of `.label` files (prediction against ground truth) and
/// returns its scores. Throws pcl_smac::Error naming the file that is missing, of the
/// wrong length, or holds an unknown raw id.
PanopticResults evaluateLabelFiles(const std::string& gt_path, const std::string& pred_path,
                                   const ClassConfig& config,
                                   PanopticEvaluatorOptions options = PanopticEvaluatorOptions());

}  // namespace pcl_smac
