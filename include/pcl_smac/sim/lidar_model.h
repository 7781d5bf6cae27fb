#pragma once
/// \file lidar_model.h
/// The sensor model: one ray per beam and azimuth step of a spinning LiDAR, cast through
/// Embree, then range noise, dropouts (glass and dark paint, random losses, weak far
/// returns), and remission from material albedo and incidence angle with noise.

#include <cstdint>

#include "pcl_smac/core/range/sensor.h"
#include "pcl_smac/sim/simulated_scan.h"

namespace pcl_smac::sim {

struct Scene;
class StaticGeometry;

/// When and how one sweep is taken.
struct SweepTiming {
  double start = 0.0;          ///< Scene time at the first column (seconds).
  double period = 0.1;         ///< Duration of one revolution (HDL-64E: 10 Hz).
  bool rolling_shutter = false;  ///< Columns fired over the sweep (ego and things move) instead of at once.
  /// With a rolling shutter: every point in the sensor frame at mid-sweep (ego motion
  /// compensated, as in SemanticKITTI) instead of the frame at its firing time. A sweep starts
  /// and ends facing backwards, so mid-sweep is when the sensor faces forward: KITTI's camera
  /// trigger and pose time, and the seam of a moving scan lies behind the vehicle.
  bool deskew = false;
  /// Scene time of the frame that deskewed points are expressed in.
  double deskewTime() const { return start + 0.5 * period; }
};

/// Scans `scene` from the ego pose with `sensor`. Points are in the sensor frame as KITTI
/// (x forward, y left, z up, sensor at the origin), in beam-major order from the top beam;
/// with a rolling shutter each point is in the sensor frame at the time its column fired.
/// `noise_seed` drives every random draw of the sensor, per ray, so the result does not
/// depend on threads.
/// `prebuilt`, when given, is the acceleration structure of scene.static_mesh (built once for
/// all the frames of a drive); the result is the same as without it.
SimulatedScan scanScene(const Scene& scene, const SensorParams& sensor, const SweepTiming& timing,
                        std::uint64_t noise_seed, const StaticGeometry* prebuilt = nullptr);

}  // namespace pcl_smac::sim
