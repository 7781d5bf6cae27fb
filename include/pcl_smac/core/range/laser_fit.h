#pragma once
/// \file laser_fit.h
/// Fitting a spinning LiDAR's lasers from real scans stored in laser order, and the
/// quantile tables used to match a simulated remission distribution to a real one.

#include <cmath>
#include <string>
#include <vector>

#include "pcl_smac/core/cloud.h"
#include "pcl_smac/core/range/sensor.h"

namespace pcl_smac {

/// Lasers fitted by fitLasers, with how well the model explains each one.
struct LaserFit {
  std::vector<LaserGeometry> lasers;    ///< Top to bottom (drop_rate left at 0).
  std::vector<double> spread_deg;       ///< Standard deviation of each laser's raw elevation.
  std::vector<double> residual_deg;     ///< Standard deviation of its residual after the fit.
  std::vector<double> points_per_scan;  ///< Mean returns of each laser per scan.
  /// Mean returns per scan of each laser in each azimuth sector (sectorOf).
  std::vector<std::vector<double>> sector_points;
  int scans_used = 0;
  std::vector<std::string> skipped;     ///< One line per scan left out, with the reason.
};

/// Fits `lasers` lasers from `scans` (each split with splitLaserRuns; a scan that does not
/// split into exactly `lasers` runs is skipped and listed). Per laser, a least-squares fit
/// of elevation = a + b sin(yaw) + c cos(yaw) + d / range over all scans, refitted once
/// without the points beyond 3 robust standard deviations; firings per revolution from the
/// median azimuth step. `names` (optional, one per scan) label the skipped scans.
/// Throws pcl_smac::Error when no scan splits into `lasers` runs.
LaserFit fitLasers(const std::vector<Cloud>& scans, int lasers, const std::vector<std::string>& names = {},
                   int sectors = 32);

/// Relative remission gains of `lasers` lasers (top to bottom, geometric mean 1) from scans
/// stored in laser order, no labels needed: for each pair of neighbouring lasers, the median
/// log ratio of the remission of their returns at the same azimuth (within `max_azimuth`
/// radians) from one surface (ranges within 3 %, nearer than 30 m, both remissions above
/// 0.02), chained from the top laser. Scans that do not split into `lasers` runs are left
/// out; a pair without such returns counts as equal. Throws pcl_smac::Error when no scan splits.
std::vector<double> fitLaserRemissionGains(const std::vector<Cloud>& scans, int lasers, double max_azimuth = 0.0025);

/// Log amplitude a of the alternation of remission between consecutive firings of a laser
/// (odd firings e^a, even e^-a brighter than their surface), from scans stored in laser order,
/// no labels needed. Over every five consecutive returns x0..x4 of one laser, one firing apart
/// (`lasers` gives each laser's firings per turn), from one surface (ranges within 1 %, nearer
/// than 30 m, remission above 0.02), with x the log remission: (x1 - (x0 + x2) / 2)^2 holds
/// 4 a^2 plus the noise, (x2 - (x0 + x4) / 2)^2 the noise alone, so a = sqrt(mean difference / 4)
/// (0 where it is negative). Scans that do not split into as many runs as `lasers` are left out;
/// 0 when no window is found.
double fitRemissionParity(const std::vector<Cloud>& scans, const std::vector<LaserGeometry>& lasers);

/// Range noise (standard deviation, metres) from scans stored in laser order, no labels
/// needed: the median of |r0 - 2 r1 + r2| over every three consecutive returns nearer than
/// `max_range`, each within `max_step` radians of the next in azimuth (neighbours along one
/// laser), divided by 1.6521 (the median of |N(0, 6 s^2)| is 1.6521 s). Near returns lie mostly
/// on the ground and on facades, locally planar, so the estimate is the noise plus what little
/// curvature they have: an upper bound. 0 when no triple is found.
double fitRangeNoise(const std::vector<Cloud>& scans, double max_range = 10.0, double max_step = 0.5 * M_PI / 180.0);

/// The remission transfer (`count` quantiles) that maps the simulated raw remission values
/// `simulated` onto the distribution of `real`, when the simulator multiplies the transferred
/// remission by e^+-`parity` on alternate firings and clamps it to [0, 1]
/// (SensorParams::remission_parity): the real values carry the alternation already, which adds
/// parity^2 to their log variance, so the targets are the real quantiles drawn towards their
/// log median by sqrt(1 - parity^2 / variance), the variance from the log interquartile range
/// (exact for log-normal values; zeros stay zero).
/// With `parity` 0 it is the plain quantile match. Empty when either side is.
RemissionTransfer fitRemissionTransfer(const std::vector<double>& simulated, const std::vector<double>& real, int count,
                                       double parity = 0.0);

/// Azimuth sector (0 .. sectors - 1, counted from azimuth -pi) of a point.
int sectorOf(const pcl::PointXYZI& p, int sectors);

/// `count` evenly spaced quantiles (levels 0, 1/(count-1), ..., 1) of `values`, which it
/// sorts. Empty when `values` is.
std::vector<double> quantiles(std::vector<double> values, int count);

}  // namespace pcl_smac
