#pragma once
/// \file oracle_backend.h
/// The ground-truth oracle: a SemanticBackend that answers with a scan's own labels, for
/// tests and for measuring the instance step alone (docs/clustering.md).

#include <cstdint>
#include <string>
#include <vector>

#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/cloud.h"
#include "pcl_smac/core/pipeline/semantic_backend.h"
#include "pcl_smac/core/range/sensor.h"

namespace pcl_smac {

/// A SemanticBackend that "predicts" the ground truth: the true class of each pixel's point
/// and the offset to its instance centre (mean xy of the instance's points, an instance
/// being a full 32-bit label of a thing class). For tests and for measuring the instance
/// step alone. `labels` must be the labels of the cloud the pipeline projects.
class GroundTruthOracleBackend : public SemanticBackend {
 public:
  struct Options {
    bool offsets = true;           ///< false: zero offsets (cluster the raw positions).
    float offset_noise_std = 0.0f; ///< Gaussian noise added to each offset component, metres.
    unsigned seed = 1;             ///< Seed of that noise.
  };
  GroundTruthOracleBackend(const Cloud& cloud, std::vector<std::uint32_t> labels, ClassConfig classes,
                           SensorParams sensor, Options options);
  GroundTruthOracleBackend(const Cloud& cloud, std::vector<std::uint32_t> labels, ClassConfig classes,
                           SensorParams sensor)
      : GroundTruthOracleBackend(cloud, std::move(labels), std::move(classes), std::move(sensor), Options()) {}
  std::string name() const override { return "oracle"; }
  SensorParams sensor() const override { return sensor_; }
  PixelPrediction predict(const RangeImage& image) override;

 private:
  std::vector<std::uint32_t> labels_;
  std::vector<int> train_;           // per point
  std::vector<float> offset_xy_;     // per point, to its instance centre
  ClassConfig classes_;
  SensorParams sensor_;
  Options options_;
};

}  // namespace pcl_smac
