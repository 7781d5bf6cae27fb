#pragma once
/// \file semantic_backend.h
/// The interface between the panoptic pipeline (core, PCL facade, tools) and whatever
/// predicts per-pixel semantics and centre offsets: the LibTorch network (pcl_smac::net)
/// or a ground-truth oracle for tests and ablations. Nothing here depends on LibTorch.

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "pcl_smac/core/bev/sma_windows.h"
#include "pcl_smac/core/range/range_projection.h"

namespace pcl_smac {

/// What the network predicts for one range image (H x W pixels, row-major).
struct PixelPrediction {
  int height = 0;
  int width = 0;
  int num_classes = 0;
  std::vector<int> semantic;          ///< H*W train id per pixel (argmax); 0 on empty pixels.
  /// H*W probability (softmax) of the `semantic` class, 0 on empty pixels; empty unless the
  /// backend was asked for it (it costs a softmax over the logits).
  std::vector<float> confidence;
  std::vector<float> offset_xy;       ///< H*W*2 predicted (dx, dy) from the point to its instance centre, metres.
  int feature_dim = 0;                ///< F, width of `features` (0 when the backend has no SMA head).
  std::vector<float> features;        ///< H*W*F per-pixel features that SMA's attention MLP consumes.
};

/// Predicts semantics and offsets on a range image; optionally scores SMA directions.
/// Implementations must be safe to call from one thread at a time (the pipeline owns
/// one backend per worker when it runs in parallel).
class SemanticBackend {
 public:
  virtual ~SemanticBackend() = default;
  /// Human-readable name ("smac-net: data/models/...", "oracle").
  virtual std::string name() const = 0;
  /// The sensor / image size the backend expects (the pipeline projects with it).
  virtual SensorParams sensor() const = 0;
  /// Runs the network (or the oracle) on a projected scan.
  virtual PixelPrediction predict(const RangeImage& image) = 0;
  /// Runs several projected scans of the same size at once (one forward pass for the
  /// network); by default one predict() after the other. Results in input order.
  virtual std::vector<PixelPrediction> predictBatch(const std::vector<const RangeImage*>& images) {
    std::vector<PixelPrediction> out;
    out.reserve(images.size());
    for (const RangeImage* image : images) out.push_back(predict(*image));
    return out;
  }
  /// Estimated peak memory, in bytes, that predictBatch() allocates for `batch` images of
  /// height x width pixels (working buffers and outputs; not the model itself). 0 = the
  /// backend does not know (the default; the oracle needs nothing beyond its outputs).
  virtual std::size_t estimateBatchBytes(std::size_t batch, int height, int width) { return 0; }
  /// Whether smaAttentionLogits is available (false: SMA falls back to equal weights).
  virtual bool hasSmaHead() const { return false; }
  /// SMA's attention MLP (eq. 5): `cell_features` is n x F (the mean of the per-pixel
  /// `features` of each occupied BEV cell, row-major); returns n x kSmaDirections logits in
  /// the order of SmaDirection (W, E, N, S, C). The softmax is applied by the caller.
  virtual std::vector<float> smaAttentionLogits(const std::vector<float>& cell_features, std::size_t n) {
    return std::vector<float>(n * kSmaDirections, 0.0f);
  }
  /// Sets the number of threads the backend may use (0 = all cores).
  virtual void setNumberOfThreads(int threads) {}
};

/// Loads a backend from a model file. The network library registers the loader for its
/// model files (pcl_smac::net); the facade and tools call this without seeing LibTorch.
/// Throws pcl_smac::Error when no loader is registered or the file is unusable.
std::unique_ptr<SemanticBackend> loadSemanticBackend(const std::string& model_path);

/// Signature of a model loader, and its registration (done once by pcl_smac::net).
using SemanticBackendLoader = std::unique_ptr<SemanticBackend> (*)(const std::string& model_path);
void registerSemanticBackendLoader(SemanticBackendLoader loader);

}  // namespace pcl_smac
