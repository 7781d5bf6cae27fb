#pragma once
/// \file net_backend.h
/// The network as a pcl_smac::SemanticBackend (the core interface the pipeline, the PCL
/// facade and the tools use without seeing LibTorch), and the model loader registration.

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "pcl_smac/core/pipeline/semantic_backend.h"
#include "pcl_smac/net/model_io.h"

namespace pcl_smac::net {

/// How NetBackend::predict() runs the network. The default is the fast path; reference() is
/// the plain eval-mode network under NoGradGuard, the baseline benchmarks and tests compare with.
struct NetInferenceOptions {
  bool fold_batchnorm = true;  ///< BatchNorm folded into the convolutions at construction (running statistics only)
  bool inference_mode = true;  ///< c10::InferenceMode instead of NoGradGuard
  /// At construction, tell glibc's malloc to keep freed activation-sized blocks for reuse
  /// instead of returning them to the system (process-wide, once; see docs/network.md,
  /// "Memory reuse"). Once any backend of the process has done so, it holds for all.
  bool keep_freed_memory = true;
  /// Also fill PixelPrediction::confidence (pseudo-labelling, diagnostics).
  bool confidence = false;
  /// Test-time mirroring: the network also runs on the scan mirrored left to right (y -> -y,
  /// the image's columns reversed, as the training's flip augmentation), and the class
  /// probabilities and centre offsets of the two passes are averaged (the mirrored pass's
  /// mapped back). The SMA features stay the unmirrored pass's. Twice the network's work.
  bool mirror_average = false;
  static NetInferenceOptions reference() { return {false, false, false, false, false}; }
};

/// SmacNet behind SemanticBackend: predict() runs the network on a range image
/// (channels_last, no autograd) and returns the per-pixel argmax, offsets and SMA
/// features; smaAttentionLogits() runs SMA's MLP. A model whose file says
/// `batch_norm_statistics scan` normalises every image with its own BatchNorm statistics
/// (each image of a batch, each remission pass and mirror image alone); its BatchNorm is
/// then never folded.
class NetBackend : public SemanticBackend {
 public:
  using InferenceOptions = NetInferenceOptions;
  /// Takes a loaded model; `name` is shown by name().
  NetBackend(LoadedModel model, std::string name, InferenceOptions options = InferenceOptions());
  std::string name() const override { return name_; }
  SensorParams sensor() const override { return model_.info.sensor; }
  PixelPrediction predict(const RangeImage& image) override;
  /// One forward pass over the images stacked along the batch dimension (they must all
  /// have the same size).
  std::vector<PixelPrediction> predictBatch(const std::vector<const RangeImage*>& images) override;
  /// Measured, not guessed: the first call for a given height runs the network once on an
  /// image of that height and min(width, 128) columns under LibTorch's memory reporting
  /// (c10::MemoryReportingInfoBase) and records the peak of the tensors alive at once;
  /// activations are linear in pixels and in the batch, so the estimate is that peak
  /// scaled by width and batch. (LibTorch tensors only: the PixelPrediction vectors are
  /// counted by PanopticPipeline::estimateBatchBytes.)
  std::size_t estimateBatchBytes(std::size_t batch, int height, int width) override;
  bool hasSmaHead() const override { return true; }
  std::vector<float> smaAttentionLogits(const std::vector<float>& cell_features, std::size_t n) override;
  /// LibTorch's intra-op threads; 0 = every core the process may run on (its CPU affinity).
  void setNumberOfThreads(int threads) override;
  const ModelInfo& info() const { return model_.info; }
  const InferenceOptions& options() const { return options_; }
  /// The network (eval mode). With fold_batchnorm its ConvBnActs hold folded weights: after
  /// changing weights or BatchNorm statistics through it, call foldBatchNorm(*network()) again.
  SmacNet& network() { return model_.net; }

 private:
  bool scanStatistics() const {
    return model_.info.batch_norm_statistics == ModelInfo::BatchNormStatistics::kScan;
  }

  LoadedModel model_;
  std::string name_;
  InferenceOptions options_;
  std::map<int, std::pair<int, std::size_t>> peak_by_height_;  ///< height -> (calibration width, peak bytes)
};

/// Loads a model file (see model_io.h) as a backend. Throws pcl_smac::Error for a
/// missing, truncated, other-architecture or other-class-count file (the class count
/// must match ClassConfig::loadDefault()).
std::unique_ptr<SemanticBackend> loadModel(const std::string& path);

/// Registers loadModel with pcl_smac::registerSemanticBackendLoader. Call it once before
/// pcl_smac::loadSemanticBackend (an explicit call, because static libraries drop
/// self-registering objects nobody references).
void registerBackend();

}  // namespace pcl_smac::net
