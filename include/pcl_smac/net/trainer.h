#pragma once
/// \file trainer.h
/// The training loop of smac_train: deterministic batches (scan index, augmentation and
/// crop all derived from the seed and the step, so --resume continues exactly), SGD with
/// momentum and a warm-up + cosine schedule, periodic validation (PQ / mIoU on a fixed
/// held-out set), a CSV log, atomic checkpoints and the best model by validation PQ;
/// optionally an exponential moving average of the weights (final_ema.smac).
/// The library does not print: the tool observes progress through callbacks.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/range/sensor.h"
#include "pcl_smac/net/losses.h"
#include "pcl_smac/net/model_io.h"
#include "pcl_smac/net/training_data.h"
#include "pcl_smac/core/eval/panoptic_evaluator.h"
#include "pcl_smac/core/pipeline/panoptic_pipeline.h"

namespace pcl_smac::net {

/// Every knob of a training run.
struct TrainOptions {
  NetConfig net;
  SensorParams sensor = SensorParams::hdl64();
  LossWeights loss;
  /// Weighted cross-entropy: w_c = (f_c + 0.001)^-power from the YAML's `content`
  /// (classWeightsFromFrequencies); 0.5 (default) or 1 (RangeNet++ / SalsaNext).
  double class_weight_power = 0.5;
  SmaParams sma;
  AugmentParams augment;
  double bfs_radius = 0.75;       ///< BFS radius of the core pipeline used for validation
  /// Per-class BFS radii of the validation pipeline (InstanceParams::bfs_radius_by_class).
  std::map<std::string, float> bfs_radius_by_class = InstanceParams::defaultBfsRadiusByClass();
  int steps = 4000;
  int batch = 2;
  int crop_width = 512;          ///< random column crops (0 = full width)
  double class_crop_share = 0.5; ///< share of crops centred on a class drawn uniformly (chooseCropColumn); 0 = uniform
  int scan_reuse = 4;            ///< crops drawn from each scan before the next one
  double lr = 0.01, momentum = 0.9, weight_decay = 1e-5;
  int warmup_steps = 100;        ///< linear warm-up, then cosine decay to lr * final_lr_ratio
  double final_lr_ratio = 0.01;
  std::uint64_t seed = 1;
  int threads = 2;
  int log_every = 10;            ///< CSV row (means of the interval) every this many steps
  int checkpoint_every = 200;
  int validate_every = 500;      ///< 0 = only at the end
  std::string out_dir;           ///< checkpoint.ckpt, log.csv, best.smac, final.smac
  /// Exponential moving average of the weights (parameters and buffers), from step
  /// ema_start on: ema = d * ema + (1 - d) * w after every step, started as a copy of the
  /// weights. Kept in the checkpoint and written as final_ema.smac at the end. 0 = off.
  double ema_decay = 0.0;
  int ema_start = 0;
  std::map<std::string, std::string> notes;  ///< provenance written into the model files
  /// Arithmetic of the training: torch::kFloat, or torch::kDouble for the network, its
  /// inputs, targets, class weights, losses, SMA and the group's collectives in double
  /// (data-parallel equality far below float32 rounding). Model files are float32 either
  /// way; the checkpoint keeps the float64 weights besides, so --resume stays exact.
  torch::ScalarType precision = torch::kFloat;
};

/// Produces training scan number `index` (deterministic in the index).
using ScanSource = std::function<LabeledScan(std::uint64_t index)>;

/// Mean loss terms of a logging interval.
struct LossRow {
  int step = 0;
  double lr = 0, total = 0, wce = 0, lovasz = 0, tv = 0, offset = 0, repel = 0, attract = 0;
  double seconds = 0;  ///< wall time since the start of the run (accumulated over resumes)
};

/// Observers (all optional).
struct TrainCallbacks {
  std::function<void(int step, const LossRow& last)> on_step;
  std::function<void(int step, const PanopticResults& scores, bool best)> on_validation;
  std::function<void(int step, const std::string& path)> on_checkpoint;
  std::function<void(std::size_t done, std::size_t total)> on_validation_progress;
};

/// Learning rate at `step` (0-based) of the schedule.
double learningRate(const TrainOptions& options, int step);

class ProcessGroup;

class Trainer {
 public:
  /// `validation` scans are scored with the evaluator (may be empty).
  Trainer(TrainOptions options, ClassConfig classes, ScanSource source, std::vector<LabeledScan> validation);
  ~Trainer();
  /// Loads out_dir/checkpoint.ckpt when it exists (returns false otherwise). Throws
  /// pcl_smac::Error when the checkpoint is unreadable or of another architecture.
  bool resume();
  /// Trains until options.steps (or until `stop_at` when positive, as if interrupted
  /// there). Writes checkpoints, the CSV log and the models (final.smac at the end).
  void run(const TrainCallbacks& callbacks = {}, int stop_at = -1);
  /// One optimisation step on the batch of `step` (exposed for tests); returns its terms.
  LossRow trainStep(int step);
  /// Validation scores of the current weights.
  PanopticResults validate(const TrainCallbacks& callbacks = {});
  /// The batch of `step` (deterministic), for tests.
  Batch makeBatch(int step);
  int step() const { return step_; }
  SmacNet& network() { return net_; }
  /// The moving average of the weights (null until it has started or when off).
  SmacNet& averagedNetwork() { return ema_; }
  ModelInfo modelInfo() const;
  /// Writes out_dir/checkpoint.ckpt atomically.
  void saveCheckpoint();
  const std::vector<std::string>& csvRows() const { return csv_; }
  /// Parameters of the core pipeline used for validation (cell, K, BFS radius).
  PanopticParams pipelineParams() const;
  /// Trains as one rank of `group` (before run): options.batch is this rank's share of a
  /// step's batch of batch x group size items, rank r taking items r*batch .. r*batch+batch-1
  /// of the single-process run with that batch; the gradients are those of the whole batch
  /// (distributedLosses). Only rank 0 validates and writes files (no weight average on the
  /// others).
  void setProcessGroup(std::shared_ptr<ProcessGroup> group);
  /// Gives every rank rank 0's step, weights, BatchNorm statistics and momentum (after
  /// rank 0's resume(); every rank calls it). No-op without a group.
  void synchronizeGroup();
  /// True when this process writes the run's files (no group, or rank 0).
  bool writes() const;

 private:
  LabeledScan scanAt(std::uint64_t index);
  /// This rank's first item of a step's batch, and the items of the whole batch.
  std::pair<int, int> batchItems() const;
  void writeCsv() const;
  void updateAverage();
  ModelInfo averageInfo() const;  ///< modelInfo() with the EMA's decay and start in the notes
  TrainOptions opt_;
  ClassConfig classes_;
  ScanSource source_;
  std::vector<LabeledScan> validation_;
  SmacNet net_{nullptr};
  SmacNet ema_{nullptr};  ///< moving average of net_'s weights (TrainOptions::ema_decay)
  std::unique_ptr<torch::optim::SGD> optimizer_;
  torch::Tensor class_weights_;
  RangeProjection projection_;
  int step_ = 0;
  double best_pq_ = -1;
  double seconds_ = 0;
  LossRow acc_;    ///< sums of the current logging interval (saved in checkpoints)
  int acc_n_ = 0;  ///< steps in the current logging interval
  std::vector<std::string> csv_;
  std::map<std::uint64_t, std::shared_ptr<LabeledScan>> cache_;
  std::shared_ptr<ProcessGroup> group_;  ///< data-parallel group (null: one process)
};

/// CSV header of log.csv.
std::string csvHeader();

}  // namespace pcl_smac::net
