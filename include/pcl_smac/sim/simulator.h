#pragma once
/// \file simulator.h
/// The LiDAR scene simulator's entry point: labelled SemanticKITTI-style scans drawn in
/// memory from a seed, one independent scene per scan or a drive through one scene.
///
/// \code
///   pcl_smac::sim::Simulator simulator;               // HDL-64E, default urban scenes
///   pcl_smac::sim::SimulatedScan scan = simulator.scan(42);
///   // scan.cloud: ~120k points in the KITTI sensor frame; scan.labels: raw id | instance << 16
/// \endcode

#include <cstdint>
#include <vector>

#include "pcl_smac/core/range/sensor.h"
#include "pcl_smac/sim/lidar_model.h"
#include "pcl_smac/sim/scene.h"
#include "pcl_smac/sim/simulated_scan.h"

namespace pcl_smac::sim {

/// Every knob of the simulator.
struct SimulatorParams {
  SensorParams sensor = SensorParams::hdl64();
  SceneParams scene;
  /// Columns fire over the sweep period while the ego and the moving things move (the raw
  /// sensor's motion distortion); off by default (every column at the same instant).
  bool rolling_shutter = false;
  /// Ego-motion compensation as in SemanticKITTI: columns fire over the sweep and every
  /// point is expressed in the sensor frame at mid-sweep, when it faces forward (implies the
  /// rolling shutter's firing times; moving things stay distorted, as in real deskewed scans).
  bool deskew = false;
  double scan_period = 0.1;     ///< Seconds per revolution (and between sequence frames).
  double ego_speed_min = 0.0;   ///< Ego speed range, m/s; each seed draws one speed.
  double ego_speed_max = 12.0;
  /// Throws pcl_smac::Error naming the first bad field (sensor fields included).
  void validate() const;
};

class Simulator {
 public:
  /// Validates `params` (throws pcl_smac::Error).
  explicit Simulator(SimulatorParams params = {});

  /// An independent random scene scanned once; deterministic for a seed; thread-safe (const),
  /// so training can call it from several threads in parallel.
  SimulatedScan scan(std::uint64_t seed) const;
  /// `count` consecutive scans of the ego vehicle driving through one scene (scan_period
  /// apart); instance ids identify the same thing across the scans. Throws when count < 1.
  std::vector<SimulatedScan> sequence(std::uint64_t seed, int count) const;
  /// Scan `index` of sequence(seed, count) alone (same bytes), for writers that resume.
  SimulatedScan sequenceScan(std::uint64_t seed, int count, int index) const;
  /// Ego poses of sequence(seed, count) in the frame of its first scan's sensor (KITTI
  /// poses.txt convention), one 4x4 matrix per scan.
  std::vector<Eigen::Matrix4f> sequencePoses(std::uint64_t seed, int count) const;

  const SimulatorParams& params() const { return params_; }

 private:
  Scene sequenceScene(std::uint64_t seed, int count) const;
  SweepTiming timing(int frame) const;
  double egoSpeed(std::uint64_t seed) const;
  SimulatorParams params_;
};

}  // namespace pcl_smac::sim
