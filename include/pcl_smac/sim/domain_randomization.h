#pragma once
/// \file domain_randomization.h
/// Per-scan perturbations of the sensor and of the remission, so that a network trained
/// on simulated scans does not lean on one exact sensor: mounting height, pitch and roll,
/// per-laser elevation jitter, extra ray drop, a remission gain and gamma, and (off by
/// default) a per-laser remission gain jitter.

#include <cstdint>

#include "pcl_smac/core/cloud.h"
#include "pcl_smac/sim/simulator.h"

namespace pcl_smac::sim {

/// Ranges of the perturbations; each scan draws uniformly within +- the value (drop: in
/// [0, value]). All zero means no randomisation.
struct DomainRandomization {
  double mount_height = 0.12;      ///< metres
  double mount_pitch_deg = 1.0;
  double mount_roll_deg = 1.0;
  double laser_jitter_deg = 0.05;  ///< added to each laser's (or beam's) elevation
  double extra_drop = 0.03;        ///< added to the sensor's dropout_rate
  double remission_gain = 0.15;    ///< remission * (1 +- gain)
  double remission_gamma = 0.15;   ///< remission ^ (1 +- gamma)
  /// Each laser's remission_gain (fitted sensors) * (1 +- value), drawn per laser and scan, so
  /// that a network reading one laser per row cannot learn a row's brightness. In [0, 0.9].
  double laser_remission_gain = 0.0;
  /// No perturbation at all.
  static DomainRandomization none() { return {0, 0, 0, 0, 0, 0, 0, 0}; }
};

/// `params` with the sensor perturbed for scan `seed` (deterministic in the seed).
SimulatorParams randomizedParams(const SimulatorParams& params, const DomainRandomization& dr, std::uint64_t seed);

/// Applies the remission gain and gamma of scan `seed` to `cloud` in place (intensity is
/// remission / intensity_scale; results clamped to [0, 1] and rounded to 0.01 as KITTI's).
void randomizeRemission(Cloud& cloud, const DomainRandomization& dr, std::uint64_t seed, double intensity_scale);

}  // namespace pcl_smac::sim
