#pragma once
/// \file shape_statistics.h
/// The shape of each class, computed the same way on real and simulated labelled scans:
/// the height profile of its points, how far from the sensor they lie, the orientation of its
/// local surfaces and their roughness. Local surfaces come from the range image the network sees: a pixel's 3 x 3
/// neighbourhood on the same surface (ranges within a tolerance) gives a plane fit whose
/// normal and residual describe the surface there.

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "pcl_smac/core/cloud.h"
#include "pcl_smac/core/range/range_projection.h"
#include "pcl_smac/core/range/sensor.h"
#include "pcl_smac/sim/scan_statistics.h"

namespace pcl_smac {
class ClassConfig;
}

namespace pcl_smac::sim {

/// Settings of ClassShapeStatistics.
struct ShapeStatisticsOptions {
  double height_min = -1.125;    ///< lowest height above the nominal ground, metres (bins centred on multiples of height_bin)
  double height_bin = 0.25;      ///< metres per height bin
  int height_bins = 60;          ///< height bins (the first and last open-ended): -1.125 .. 13.875 m
  double verticality_bin = 0.05;  ///< bin of |n_z| (0: vertical surface, 1: horizontal)
  double roughness_bin = 0.005;  ///< metres per roughness bin
  int roughness_bins = 40;       ///< roughness bins (the last one open-ended): 0 .. 0.2 m
  double distance_bin = 2.5;     ///< metres per bin of horizontal distance from the sensor
  int distance_bins = 20;        ///< distance bins (the last one open-ended): 0 .. 50 m
  double range_tolerance = 0.1;  ///< a neighbour is on the pixel's surface within this relative range
  int min_neighbours = 5;        ///< valid pixels of the 3 x 3 window (the centre included) for a plane fit
  double along_laser_bin = 0.002;       ///< metres per bin of the second difference along a laser
  int along_laser_bins = 100;           ///< its bins (the last one open-ended): 0 .. 0.2 m
  double along_laser_max_range = 20.0;  ///< only points nearer than this (metres) count
  double along_laser_max_step_deg = 0.5;  ///< consecutive points farther apart in azimuth are not neighbours
};

/// Height, surface orientation and roughness per train class of labelled scans.
///  - height: z of each point plus the projection's mount_height (height above the nominal
///    ground of the sensor frame);
///  - distance: the horizontal distance of each point from the sensor, sqrt(x^2 + y^2);
///  - verticality: |n_z| of the least-squares plane through the pixel's 3 x 3 neighbours on the
///    same surface (1 for a road, 0 for a facade);
///  - roughness: the root mean square distance of those neighbours from the plane (the square
///    root of the smallest eigenvalue of their covariance), metres;
///  - along_laser: |r(i-1) - 2 r(i) + r(i+1)| of three consecutive points of the cloud of one
///    class, each within `along_laser_max_step_deg` of the next in azimuth (neighbours along one
///    laser in a scan stored in laser order, as KITTI's and the simulator's are), nearer than
///    `along_laser_max_range`: the range texture the network sees along a row at the scan's own
///    resolution, before projection. For i.i.d. range noise of standard deviation s on a plane
///    seen head-on its median is 1.65 s.
/// A pixel counts for the class of the point that won it.
class ClassShapeStatistics {
 public:
  struct Shape {
    Histogram height, verticality, roughness, distance, along_laser;
  };

  /// Throws pcl_smac::Error for bad options.
  explicit ClassShapeStatistics(const SensorParams& projection = SensorParams::hdl64(),
                                ShapeStatisticsOptions options = ShapeStatisticsOptions());

  /// Adds one labelled scan (one label per point; throws pcl_smac::Error otherwise). An
  /// unlabelled scan (no labels) adds nothing.
  void add(const Cloud& cloud, const std::vector<std::uint32_t>& labels, const ClassConfig& config);

  const std::map<int, Shape>& classes() const { return classes_; }
  const ShapeStatisticsOptions& options() const { return options_; }

 private:
  Shape& shapeOf(int train);
  RangeProjection projection_;
  ShapeStatisticsOptions options_;
  std::map<int, Shape> classes_;
};

/// The q-quantile (0..1) of a histogram's values, at the centre of the bin where it falls,
/// plus `offset` (the value of the first bin's lower edge); empty for an empty histogram.
std::optional<double> histogramQuantile(const Histogram& h, double q, double offset = 0.0);

}  // namespace pcl_smac::sim
