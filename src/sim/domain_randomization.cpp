#include "pcl_smac/sim/domain_randomization.h"

#include <algorithm>
#include <cmath>

#include "pcl_smac/core/error.h"
#include "pcl_smac/sim/random.h"

namespace pcl_smac::sim {
namespace {

// Streams of the per-scan draws, independent of the simulator's own.
constexpr std::uint64_t kSensorStream = 0xD0A1ull, kRemissionStream = 0xD0A2ull;

}  // namespace

SimulatorParams randomizedParams(const SimulatorParams& params, const DomainRandomization& dr, std::uint64_t seed) {
  SimulatorParams p = params;
  Rng rng = Rng(seed).fork(kSensorStream);
  SensorParams& s = p.sensor;
  s.mount_height += rng.uniform(-dr.mount_height, dr.mount_height);
  s.mount_pitch_deg += rng.uniform(-dr.mount_pitch_deg, dr.mount_pitch_deg);
  s.mount_roll_deg += rng.uniform(-dr.mount_roll_deg, dr.mount_roll_deg);
  s.dropout_rate = std::min(0.5, s.dropout_rate + rng.uniform(0.0, dr.extra_drop));
  if (dr.laser_jitter_deg > 0.0) {
    if (!s.lasers.empty()) {
      for (LaserGeometry& l : s.lasers) l.elevation_deg += rng.uniform(-dr.laser_jitter_deg, dr.laser_jitter_deg);
    } else {
      s.beam_elevations_deg = s.beamElevationsDeg();
      for (double& e : s.beam_elevations_deg) e += rng.uniform(-dr.laser_jitter_deg, dr.laser_jitter_deg);
    }
  }
  if (!(dr.laser_remission_gain >= 0.0 && dr.laser_remission_gain <= 0.9))
    throw Error("the per-laser remission gain jitter must be in [0, 0.9]");
  if (dr.laser_remission_gain > 0.0) {
    for (LaserGeometry& l : s.lasers) l.remission_gain *= 1.0 + rng.uniform(-dr.laser_remission_gain, dr.laser_remission_gain);
  }
  return p;
}

void randomizeRemission(Cloud& cloud, const DomainRandomization& dr, std::uint64_t seed, double intensity_scale) {
  if (dr.remission_gain == 0.0 && dr.remission_gamma == 0.0) return;
  Rng rng = Rng(seed).fork(kRemissionStream);
  const double gain = 1.0 + rng.uniform(-dr.remission_gain, dr.remission_gain);
  const double gamma = 1.0 + rng.uniform(-dr.remission_gamma, dr.remission_gamma);
  for (auto& p : cloud) {
    const double r = std::clamp(p.intensity * intensity_scale, 0.0, 1.0);
    const double out = std::round(std::clamp(gain * std::pow(r, gamma), 0.0, 1.0) * 100.0) / 100.0;
    p.intensity = static_cast<float>(out / intensity_scale);
  }
}

}  // namespace pcl_smac::sim
