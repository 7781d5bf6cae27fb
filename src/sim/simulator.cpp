#include "pcl_smac/sim/simulator.h"

#include <string>

#include "pcl_smac/core/error.h"
#include "pcl_smac/sim/lidar_model.h"
#include "pcl_smac/sim/random.h"
#include "pcl_smac/sim/ray_caster.h"

namespace pcl_smac::sim {

void SimulatorParams::validate() const {
  sensor.validate();
  scene.validate();
  if (!(scan_period > 0.0 && scan_period <= 10.0)) throw Error("simulator scan_period must be in (0, 10] seconds");
  if (!(ego_speed_min >= 0.0 && ego_speed_max >= ego_speed_min && ego_speed_max <= 60.0))
    throw Error("simulator ego speeds must satisfy 0 <= ego_speed_min <= ego_speed_max <= 60 m/s");
}

Simulator::Simulator(SimulatorParams params) : params_(std::move(params)) { params_.validate(); }

double Simulator::egoSpeed(std::uint64_t seed) const {
  Rng rng(mix64(seed) ^ 0x5EEDull);
  return rng.uniform(params_.ego_speed_min, params_.ego_speed_max);
}

SweepTiming Simulator::timing(int frame) const {
  SweepTiming timing;
  timing.start = frame * params_.scan_period;
  timing.period = params_.scan_period;
  timing.rolling_shutter = params_.rolling_shutter || params_.deskew;
  timing.deskew = params_.deskew;
  return timing;
}

SimulatedScan Simulator::scan(std::uint64_t seed) const {
  const Scene scene = generateScene(params_.scene, seed, egoSpeed(seed), 0.0);
  return scanScene(scene, params_.sensor, timing(0), seed);
}

Scene Simulator::sequenceScene(std::uint64_t seed, int count) const {
  if (count < 1) throw Error("simulator sequence needs at least one scan (got " + std::to_string(count) + ")");
  const double speed = egoSpeed(seed);
  return generateScene(params_.scene, seed, speed, speed * params_.scan_period * count);
}

SimulatedScan Simulator::sequenceScan(std::uint64_t seed, int count, int index) const {
  if (index < 0 || index >= count)
    throw Error("simulator sequence scan index " + std::to_string(index) + " outside 0.." + std::to_string(count - 1));
  const Scene scene = sequenceScene(seed, count);
  // The same two-level structure as sequence() uses, so that the bytes are the same.
  const StaticGeometry static_geometry(scene.static_mesh);
  return scanScene(scene, params_.sensor, timing(index), mix64(seed) + static_cast<std::uint64_t>(index), &static_geometry);
}

std::vector<SimulatedScan> Simulator::sequence(std::uint64_t seed, int count) const {
  const Scene scene = sequenceScene(seed, count);
  const StaticGeometry static_geometry(scene.static_mesh);  // built once for all frames
  std::vector<SimulatedScan> scans;
  scans.reserve(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    scans.push_back(scanScene(scene, params_.sensor, timing(k), mix64(seed) + static_cast<std::uint64_t>(k), &static_geometry));
  }
  return scans;
}

std::vector<Eigen::Matrix4f> Simulator::sequencePoses(std::uint64_t seed, int count) const {
  const Scene scene = sequenceScene(seed, count);
  // The pose of the frame each scan's points are in: mid-sweep when deskewed, else its start.
  const auto frameTime = [&](int k) { return params_.deskew ? timing(k).deskewTime() : timing(k).start; };
  const Eigen::Affine3f first_inv = scene.egoPoseAt(frameTime(0)).inverse();
  std::vector<Eigen::Matrix4f> poses;
  for (int k = 0; k < count; ++k) poses.push_back((first_inv * scene.egoPoseAt(frameTime(k))).matrix());
  return poses;
}

}  // namespace pcl_smac::sim
