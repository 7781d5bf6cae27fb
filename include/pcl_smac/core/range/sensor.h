#pragma once
/// \file sensor.h
/// LiDAR sensor parameters as a value type with presets, shared by the range projection
/// and the simulator, and loadable from a YAML file (see data/sensors/*.yaml).

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace pcl_smac {

/// How a range projection gives image rows to a cloud's points.
enum class RowAssignment {
  /// Each point to the row of its own elevation, as the reference tools project.
  kByElevation,
  /// When a cloud splits into exactly `height` laser runs (points in laser order, as KITTI's
  /// .bin files and the simulator store them; splitLaserRuns), every point of a laser to the
  /// row of that laser's median elevation in the scan. A real laser's elevation wanders over
  /// several rows within a sweep (deskewing, tilt); so each laser keeps one row. Other clouds
  /// are projected by elevation.
  kLaserMedian,
  /// As kLaserMedian, but a laser's row is its rank among the scan's lasers by median
  /// elevation (the highest laser row 0), one laser per row ("scan unfolding"). No row is then
  /// shared by two lasers or left empty, whatever small offsets move a laser's median across a
  /// row boundary. Lasers without a projected point take no row.
  kLaserRank,
};

/// One laser of a spinning LiDAR as fitted from real scans (smac_fit_sensor). Seen from the
/// sensor frame's origin, a return at range r and azimuth yaw has the elevation
/// elevation_deg + sin_deg sin(yaw) + cos_deg cos(yaw) + (180 / pi) origin_z / r: the laser
/// fires from (0, 0, origin_z) at a tilted cone.
struct LaserGeometry {
  double elevation_deg = 0.0;  ///< Cone elevation.
  double origin_z = 0.0;       ///< Height of the laser's origin above the frame origin, metres.
  double sin_deg = 0.0;        ///< Tilt term in sin(yaw), degrees.
  double cos_deg = 0.0;        ///< Tilt term in cos(yaw), degrees.
  int firings = 0;             ///< Firings per revolution (0: the image width).
  double drop_rate = 0.0;      ///< Share of this laser's returns lost beyond the sensor's dropout_rate.
  /// Share of returns lost by azimuth sector (sector k covers azimuths [k, k + 1) * 2 pi / n
  /// counted from -pi); replaces drop_rate when set. Models what a mean rate cannot: the
  /// ego vehicle's body hiding the lowest lasers ahead and behind.
  std::vector<double> sector_drop;
  /// Relative sensitivity of this laser (the lasers' geometric mean is 1): the simulator
  /// multiplies the raw remission of its returns by it before the remission transfer, so that
  /// neighbouring lasers see one surface as differently bright as a real sensor's do.
  double remission_gain = 1.0;
};

/// Piecewise-linear remission transfer for one class: the simulator's raw remission at the
/// quantiles `from` maps to the real sensor's remission at the same quantiles `to`
/// (histogram matching). Both ascending, same length >= 2.
struct RemissionTransfer {
  std::vector<double> from;
  std::vector<double> to;
  /// The transferred value of `remission` (clamped at the ends of `from`).
  double apply(double remission) const;
  /// apply() when `hi` is the first index >= 1 with from[hi] >= remission, and
  /// from.front() < remission < from.back().
  double applyAt(double remission, std::size_t hi) const;
};

/// A RemissionTransfer with an index over its range, for transferring many values: apply()
/// gives exactly RemissionTransfer::apply, finding the segment from a table of uniform bins
/// instead of searching the quantiles. Keeps a pointer to `transfer`, which must outlive it.
class RemissionTransferTable {
 public:
  explicit RemissionTransferTable(const RemissionTransfer& transfer, int bins = 1024);
  double apply(double remission) const;

 private:
  const RemissionTransfer* transfer_;
  double lo_ = 0.0, inv_step_ = 0.0;
  std::vector<std::uint32_t> first_;  ///< per bin, the first index >= 1 whose quantile is at least the bin's start
};

/// One row of the stored remission's dependence on range (smac_fit_sensor): at `range`
/// metres a return's remission is multiplied by `gain`, and it is stored as 0 with
/// probability `zero` (real HDL-64E returns darken and vanish to 0 beyond about 30 m).
struct RemissionRangeRow {
  double range = 0.0;
  double gain = 1.0;
  double zero = 0.0;
};

/// Geometry of a spinning LiDAR and of its range image.
struct SensorParams {
  std::string name;              ///< Preset or file name, for messages.
  int height = 64;               ///< Range image rows (beams).
  int width = 2048;              ///< Range image columns (azimuth steps).
  double fov_up_deg = 3.0;       ///< Upper edge of the projection field of view.
  double fov_down_deg = -25.0;   ///< Lower edge (negative: below the horizon).
  double min_range = 0.9;        ///< Returns closer than this are dropped (simulator).
  double max_range = 120.0;      ///< Returns farther than this are dropped (simulator).
  double mount_height = 1.73;    ///< Sensor height above the ground (simulator).
  double mount_pitch_deg = 0.0;  ///< Sensor pitch about its y axis, degrees (simulator).
  double mount_roll_deg = 0.0;   ///< Sensor roll about its x axis, degrees (simulator).
  /// Beam elevations in degrees, top to bottom; the simulator casts these. Empty means
  /// `height` beams spread evenly over the field of view.
  std::vector<double> beam_elevations_deg;
  double range_noise_std = 0.02;  ///< Gaussian range noise, metres (simulator).
  double dropout_rate = 0.02;     ///< Fraction of valid returns randomly lost (simulator).
  /// Mean length, in firings, of a run of lost returns along one laser (simulator): the
  /// rates (dropout_rate, each laser's drop) are kept, but lost returns come in runs, as a
  /// real sensor's do, instead of ray by ray. 1: each ray is drawn alone.
  double drop_run_length = 1.0;
  /// Log amplitude of the alternation of remission between consecutive firings of a laser
  /// (simulator): odd firings' remission times exp(+a), even firings' times exp(-a), after the
  /// transfer. A real HDL-64E's consecutive returns alternate so (smac_fit_sensor); 0: none.
  double remission_parity = 0.0;
  double intensity_scale = 1.0;   ///< Multiplies stored intensity to get remission in [0,1].
  /// Projection: how points are given image rows (columns are by azimuth in every mode).
  RowAssignment row_assignment = RowAssignment::kByElevation;
  /// Whether the projection gives rows by laser (kLaserMedian or kLaserRank).
  bool rowsByLaser() const { return row_assignment != RowAssignment::kByElevation; }
  /// Fitted lasers, top to bottom (simulator). When set they replace beam_elevations_deg.
  std::vector<LaserGeometry> lasers;
  /// Remission transfer by raw semantic id (simulator); classes without one keep the raw model.
  std::map<int, RemissionTransfer> remission_transfer;
  /// Remission by range (simulator), applied after the transfer; rows ascending in range,
  /// interpolated linearly between them and constant beyond the first and the last. Empty:
  /// remission does not depend on range.
  std::vector<RemissionRangeRow> remission_by_range;
  /// The gain and zero probability of remission_by_range at `range` (gain 1, zero 0 when empty).
  RemissionRangeRow remissionAtRange(double range) const;

  /// Velodyne HDL-64E as SemanticKITTI methods project it: 64 x 2048, +3 / -25 deg;
  /// beams follow the spec sheet's two-block elevation table (+2.0 .. -24.8 deg). Preset
  /// name "hdl64-spec"; the preset "hdl64" is this plus the fitted sensor file.
  static SensorParams hdl64();
  /// The HDL-64E fitted from real KITTI scans: hdl64() with the lasers and remission transfer
  /// of the installed data file sensors/hdl64.yaml. Throws pcl_smac::Error when it is missing.
  static SensorParams hdl64Fitted();
  /// Velodyne HDL-32E (nuScenes): 32 x 1024, +10 / -30 deg.
  static SensorParams hdl32();
  /// Velodyne VLP-16: 16 x 1024, +15 / -15 deg.
  static SensorParams vlp16();
  /// Ouster OS1-128: 128 x 2048, +22.5 / -22.5 deg.
  static SensorParams os1_128();
  /// A preset by name: hdl64 (fitted), hdl64-spec, hdl32, vlp16, os1-128 (also os1_128, os128).
  /// Throws pcl_smac::Error listing the known names.
  static SensorParams preset(const std::string& name);
  /// Known preset names.
  static std::vector<std::string> presetNames();
  /// Loads a sensor YAML file: optional `base: <preset>` then any field above by name
  /// (`lasers`, `remission_transfer` and `remission_by_range` as writeSensorFile writes them).
  static SensorParams load(const std::string& path);
  /// A preset name, or a path to a YAML file when `name_or_path` ends in .yaml/.yml.
  static SensorParams fromNameOrFile(const std::string& name_or_path);

  /// Total vertical field of view in radians.
  double fovRad() const;
  /// Elevations actually cast: `beam_elevations_deg`, or an even spread when empty.
  std::vector<double> beamElevationsDeg() const;
  /// Largest range image validate() accepts: 2^24 pixels (4096 x 4096, 64x an OS1-128
  /// image); the projection needs about 48 bytes per pixel.
  static constexpr long long kMaxImagePixels = 1LL << 24;
  /// Throws pcl_smac::Error when a field is out of range (non-positive size, more than
  /// kMaxImagePixels pixels, empty fov, fewer fitted lasers than image rows, a laser, a
  /// remission transfer or a remission-by-range row out of range, a drop run length below 1, a remission parity outside [0, 1], a laser remission gain outside (0, 10]).
  void validate() const;
};

/// Writes `sensor` as a YAML file that SensorParams::load reads back to the same values to 9
/// significant digits (through a temporary file and a rename). `header` lines are written as comments first.
void writeSensorFile(const std::string& path, const SensorParams& sensor, const std::vector<std::string>& header = {});

}  // namespace pcl_smac
