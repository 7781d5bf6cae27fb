#pragma once
/// \file model_io.h
/// Model files (.smac): a short text header (format version, architecture, class count,
/// sensor, input normalisation, SMA / BFS parameters, training provenance) followed by the
/// parameters and buffers of SmacNet as a LibTorch archive, guarded by its size and CRC-32
/// in the header. A missing, truncated, corrupt, other-architecture or other-class-count
/// file is a pcl_smac::Error naming the file.

#include <cstdint>
#include <map>
#include <string>

#include "pcl_smac/core/pipeline/panoptic_pipeline.h"
#include "pcl_smac/core/range/range_projection.h"
#include "pcl_smac/core/range/sensor.h"
#include "pcl_smac/net/net_config.h"
#include "pcl_smac/net/sma_torch.h"
#include "pcl_smac/net/smac_net.h"

namespace pcl_smac::net {

/// Current model file format version. Version 2 added `weights_crc32`, so that LibTorch's
/// archive reader only ever sees the bytes the writer produced;
/// scripts/upgrade_model_format.py converts version 1 files.
constexpr int kModelFormatVersion = 2;

/// Everything a model file says besides the weights.
struct ModelInfo {
  NetConfig config;
  SensorParams sensor = SensorParams::hdl64();
  ChannelNormalization normalization;
  SmaParams sma;
  double bfs_radius = 0.75;              ///< BFS radius r on SMA's output, metres
  /// What the network's remission channel carries: the remission of each pixel; or (a model
  /// trained with `--remission-dropout 1`, which reads shape alone) every occupied pixel the
  /// image's mean remission; or both: the network runs on each of the two inputs and their
  /// outputs are averaged (for a model trained with a dropout between 0 and 1, which knows
  /// both). Written to the header only when it is not per-pixel.
  enum class RemissionInput { kPerPixel, kScanMean, kBoth };
  RemissionInput remission_input = RemissionInput::kPerPixel;
  /// Which statistics the BatchNorm layers normalise with at inference: the running ones
  /// estimated in training (or by adaptBatchNorm), or each scan's own, per channel over the
  /// image's pixels (test-time normalisation: every scan adapts only itself). Written to the
  /// header only when it is not running.
  enum class BatchNormStatistics { kRunning, kScan };
  BatchNormStatistics batch_norm_statistics = BatchNormStatistics::kRunning;
  std::map<std::string, std::string> notes;  ///< provenance (command, seed, commit, step...)
};

/// The header spelling of a RemissionInput ("per-pixel", "scan-mean", "both"), and back;
/// parseRemissionInput throws pcl_smac::Error for any other word.
std::string toString(ModelInfo::RemissionInput input);
ModelInfo::RemissionInput parseRemissionInput(const std::string& word);

/// The header spelling of a BatchNormStatistics ("running", "scan"), and back;
/// parseBatchNormStatistics throws pcl_smac::Error for any other word.
std::string toString(ModelInfo::BatchNormStatistics statistics);
ModelInfo::BatchNormStatistics parseBatchNormStatistics(const std::string& word);

/// A model in memory: the network (eval mode) and its description.
struct LoadedModel {
  SmacNet net{nullptr};
  ModelInfo info;
};

/// Serialises the header and the network to bytes / to a file (atomically). The weights
/// are written in float32 whatever the network's precision (a float64 network, as
/// `smac_train --precision float64` trains, is converted), so every reader reads them.
std::string serializeModel(SmacNet& net, const ModelInfo& info);
void saveModel(const std::string& path, SmacNet& net, const ModelInfo& info);

/// Parses a model from bytes (`source` names it in errors) or reads a file.
/// `expected_classes` > 0 makes a different class count an error.
LoadedModel parseModel(const std::string& bytes, const std::string& source, int expected_classes = -1);
LoadedModel readModel(const std::string& path, int expected_classes = -1);

/// The pipeline parameters a model file implies: the pipeline's defaults with the model's
/// BEV cell, SMA kernel and BFS radius.
PanopticParams pipelineParams(const ModelInfo& info);

/// Copies parameters and buffers from `from` into `to` (same architecture; converted to
/// the precision of `to`).
void copyWeights(SmacNet& from, SmacNet& to);

/// A network of `config` with `from`'s weights in `dtype`, in eval mode, built without
/// drawing from LibTorch's global generator (so a copy taken during a training run never
/// changes its random stream).
SmacNet copyOfNetwork(SmacNet& from, const NetConfig& config, torch::ScalarType dtype = torch::kFloat);

}  // namespace pcl_smac::net
