#pragma once
/// \file scan_statistics.h
/// Statistics that compare simulated scans with real ones, computed the same way for both:
/// per-class point fractions, points per scan, a range histogram, things per scan and the
/// point counts of things (ScanStatistics); the range image the network sees, the lasers'
/// elevations, remission distributions and ray drop (RangeImageStatistics); and the
/// realism thresholds checked on the two (checkRealism).

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "pcl_smac/core/cloud.h"
#include "pcl_smac/core/range/laser_runs.h"
#include "pcl_smac/core/range/range_projection.h"
#include "pcl_smac/core/range/sensor.h"

namespace pcl_smac {
class ClassConfig;
}

namespace pcl_smac::sim {

class ScanStatistics {
 public:
  /// Range histogram bin width (metres) and number of bins (the last bin is open-ended).
  explicit ScanStatistics(double bin_width = 10.0, int bins = 10);

  /// Adds one scan (xyz + labels, same length; throws pcl_smac::Error otherwise). A thing is
  /// a distinct (raw semantic, instance) pair with instance > 0 whose class `config` calls a
  /// thing class.
  void add(const Cloud& cloud, const std::vector<std::uint32_t>& labels, const ClassConfig& config);

  std::size_t scans() const { return points_per_scan_.size(); }
  const std::vector<std::size_t>& pointsPerScan() const { return points_per_scan_; }
  const std::vector<std::size_t>& thingsPerScan() const { return things_per_scan_; }
  /// Points of each thing (one entry per thing per scan).
  const std::vector<std::size_t>& thingPoints() const { return thing_points_; }
  /// Points per raw semantic id over all scans.
  const std::map<std::uint32_t, std::size_t>& rawCounts() const { return raw_counts_; }
  /// Points per train id over all scans.
  const std::map<int, std::size_t>& trainCounts() const { return train_counts_; }
  /// Scans in which each train id occurs.
  const std::map<int, std::size_t>& trainScans() const { return train_scans_; }
  const std::vector<std::size_t>& rangeHistogram() const { return range_hist_; }
  double binWidth() const { return bin_width_; }
  std::size_t totalPoints() const { return total_points_; }
  /// Mean remission per raw id.
  std::map<std::uint32_t, double> meanRemission() const;

 private:
  double bin_width_;
  std::vector<std::size_t> points_per_scan_, things_per_scan_, thing_points_, range_hist_;
  std::map<std::uint32_t, std::size_t> raw_counts_;
  std::map<std::uint32_t, double> remission_sum_;
  std::map<std::uint32_t, std::size_t> remission_count_;  // points with a finite remission
  std::map<int, std::size_t> train_counts_, train_scans_;
  std::size_t total_points_ = 0;
};

/// The q-quantile (0..1) of values (nearest rank); 0 for an empty list.
double quantile(std::vector<std::size_t> values, double q);

/// A histogram of values in [0, (bins) * width): bin k holds [k w, (k + 1) w); values below 0
/// go to the first bin, values above the last edge to the last. A value within 0.1 % of a
/// bin width below an edge counts in the bin above it, so values quantised to multiples of
/// the width (KITTI stores remission in 0.01 steps) land in their own bin whatever their
/// float rounding. Non-finite values are not counted.
class Histogram {
 public:
  /// Throws pcl_smac::Error unless width > 0 and bins >= 1.
  Histogram(double width, int bins);
  void add(double value);
  /// Adds another histogram of the same shape (throws otherwise).
  void add(const Histogram& other);
  double width() const { return width_; }
  const std::vector<std::size_t>& counts() const { return counts_; }
  std::size_t total() const { return total_; }

 private:
  double width_;
  std::vector<std::size_t> counts_;
  std::size_t total_ = 0;
};

/// Total-variation distance of two histograms of the same shape: half the sum of the
/// absolute differences of their normalised counts (0 = equal, 1 = disjoint). Empty when
/// either has no values; throws pcl_smac::Error when the shapes differ.
std::optional<double> totalVariation(const Histogram& a, const Histogram& b);

/// Elevation of one laser over one sweep: median and (population) standard deviation of
/// atan2(z, hypot(x, y)) of its finite points, degrees.
struct LaserElevation {
  double median_deg = 0;
  double std_deg = 0;
  std::size_t points = 0;
};
/// The elevation of each run (laser) of a cloud; a run without finite points has points 0.
std::vector<LaserElevation> laserElevations(const Cloud& cloud, const std::vector<LaserRun>& runs);

/// Where one laser's sweep closes. A run in laser order starts facing forward with the azimuth
/// rising, wraps at +-pi behind and ends facing forward again; `ahead_m` is the horizontal range
/// of its first returns less that of its last ones (either side of forward), `behind_m` that of
/// its returns just before the wrap (behind, left) less those just after it (behind, right),
/// each the median of `window` returns. A scan deskewed while the sensor moves has its ground
/// rings jump by the sweep's travel where the sweep starts and ends. `valid` is false when the
/// run has no wrap with `window` finite returns on either side of it and of its ends.
struct LaserSeam {
  double ahead_m = 0.0;
  double behind_m = 0.0;
  bool valid = false;
};
LaserSeam laserSeam(const Cloud& cloud, const LaserRun& run, std::size_t window = 10);

/// Seam of one scan: the medians of laserSeam over its lowest quarter of lasers (the rings on
/// the ground around the vehicle), over the lasers with a valid seam.
struct ScanSeam {
  double ahead_m = 0.0;
  double behind_m = 0.0;
};

/// Returned and dropped rays of one range bin (see RangeImageStatistics::rayDrop).
struct RayDropBin {
  std::size_t returned = 0;
  std::size_t dropped = 0;
  /// dropped / (dropped + returned), 0 when both are 0.
  double rate() const { return returned + dropped ? static_cast<double>(dropped) / (returned + dropped) : 0.0; }
};

/// Sums for the correlation of the remission of neighbouring pixels (a, b).
struct NeighbourCorrelation {
  double n = 0, sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  void add(double a, double b) {
    n += 1;
    sa += a;
    sb += b;
    saa += a * a;
    sbb += b * b;
    sab += a * b;
  }
  /// Pearson correlation, 0 with fewer than two pairs or no variance.
  double value() const;
};

/// Settings of RangeImageStatistics.
struct RangeImageStatisticsOptions {
  /// Lasers per scan: the per-laser statistics use the scans that split into exactly this
  /// many runs (splitLaserRuns); 0 means the projection's height.
  int lasers = 0;
  double class_remission_bin = 0.02;  ///< remission histogram bin per class
  double all_remission_bin = 0.01;    ///< remission histogram bin over all points
  double zero_remission = 0.005;      ///< remission below this is a zero return (KITTI: exactly 0)
  int drop_max_gap = 2;               ///< longest run of empty pixels in a row counted as dropped rays
  double drop_range_tolerance = 0.05;  ///< relative range difference allowed between the run's two neighbours
  double drop_bin_width = 10.0;       ///< metres per ray-drop bin
  int drop_bins = 8;                  ///< ray-drop bins, the last one open-ended
  /// Range bins of the remission-by-range histograms (metres per bin; the last bin is
  /// open-ended), the same 0.01 remission bins as over all points.
  double remission_range_bin_width = 10.0;
  int remission_range_bins = 6;
};

/// Statistics of the range image the network sees and of the raw returns, accumulated
/// scan by scan, the same for real and simulated scans:
///  - fill: the share of occupied pixels of the projection, per row and over the image;
///  - per laser: the median and standard deviation of each laser's elevation over its
///    sweep, averaged over the scans (lasers found with splitLaserRuns);
///  - per scan: where the sweep closes (ScanSeam), ahead and behind;
///  - remission: a histogram over all points, and per train class of labelled scans, with
///    the share of zero returns per class;
///  - ray drop by range, in the range image: a run of at most drop_max_gap empty pixels in
///    a row (cyclic in azimuth) whose valid neighbours on both sides agree in range within
///    drop_range_tolerance is that many dropped rays at the neighbours' mean range; every
///    valid pixel is a returned ray at its own range. Longer runs (sky, out of range, laser
///    gaps between rows) and runs at depth edges are not counted;
///  - remission by range: a histogram over all points of each range bin (the sensor's
///    distance to the point), so a fall-off of remission with range shows;
///  - remission texture per train class of labelled scans: the correlation of the remission
///    of horizontally adjacent pixels of the same class whose ranges agree within
///    drop_range_tolerance (near 1 for a smooth surface, near 0 for speckle).
/// Remission is the stored intensity times the projection's intensity_scale.
class RangeImageStatistics {
 public:
  explicit RangeImageStatistics(const SensorParams& projection = SensorParams::hdl64(),
                                RangeImageStatisticsOptions options = RangeImageStatisticsOptions());

  /// Adds one scan. `labels` is empty for an unlabelled scan, else one label per point
  /// (throws pcl_smac::Error otherwise); per-class statistics use labelled scans only.
  void add(const Cloud& cloud, const std::vector<std::uint32_t>& labels, const ClassConfig& config);

  std::size_t scans() const { return scans_; }
  std::size_t labelledScans() const { return labelled_scans_; }
  const RangeProjection& projection() const { return projection_; }
  const RangeImageStatisticsOptions& options() const { return options_; }

  /// Share of occupied pixels of each row over all scans.
  std::vector<double> rowFill() const;
  /// Share of occupied pixels over all scans.
  double pixelFill() const;
  /// The range image of the first scan added (empty before).
  const RangeImage& firstImage() const { return first_image_; }

  /// Scans that split into the expected number of lasers (the rest are left out of laserElevations).
  std::size_t laserScans() const { return laser_scans_; }
  /// Per laser, the median and standard deviation averaged over laserScans() (points summed).
  std::vector<LaserElevation> laserElevations() const;
  /// The seam of each of laserScans() that has one (see ScanSeam).
  const std::vector<ScanSeam>& seams() const { return seams_; }

  const Histogram& remission() const { return all_remission_; }
  /// Remission over all points of each range bin (options().remission_range_bin_width).
  const std::vector<Histogram>& remissionByRange() const { return range_remission_; }
  /// Remission per train id (labelled scans; raw ids outside the class table are left out).
  const std::map<int, Histogram>& classRemission() const { return class_remission_; }
  /// Share of zero returns per train id.
  std::map<int, double> zeroRemissionShare() const;
  const std::vector<RayDropBin>& rayDrop() const { return ray_drop_; }
  /// Ray drop per train id of labelled scans, all ranges: a dropped run counts for the class
  /// of its nearer neighbour, a returned ray for its own class.
  const std::map<int, RayDropBin>& classRayDrop() const { return class_ray_drop_; }
  /// Neighbour remission correlation per train id (labelled scans), of horizontally adjacent
  /// pixels (one laser, consecutive firings).
  std::map<int, double> classNeighbourCorrelation() const;
  /// The same for vertically adjacent pixels (neighbouring lasers): below the horizontal one
  /// where the lasers differ in sensitivity.
  std::map<int, double> classVerticalNeighbourCorrelation() const;

 private:
  void addRayDrop(const RangeImage& image, const std::vector<int>& point_train);
  void addNeighbourCorrelation(const RangeImage& image, const std::vector<int>& point_train);
  RangeProjection projection_;
  RangeImageStatisticsOptions options_;
  std::size_t scans_ = 0, labelled_scans_ = 0, laser_scans_ = 0;
  std::vector<std::size_t> row_occupied_;
  RangeImage first_image_;
  std::vector<double> median_sum_, std_sum_;
  std::vector<std::size_t> laser_points_, laser_count_;
  std::vector<ScanSeam> seams_;
  Histogram all_remission_;
  std::vector<Histogram> range_remission_;
  std::map<int, Histogram> class_remission_;
  std::map<int, std::size_t> class_zero_;
  std::vector<RayDropBin> ray_drop_;
  std::map<int, RayDropBin> class_ray_drop_;
  std::map<int, NeighbourCorrelation> class_neighbours_, class_vertical_neighbours_;
};

/// The thresholds of the realism report (simulated against real).
struct RealismThresholds {
  double row_fill_mean_abs = 0.05;  ///< mean over rows of |fill difference|
  double row_fill_max_abs = 0.15;   ///< no row off by more
  double pixel_fill = 0.03;         ///< |pixel fill difference|
  double remission_tv_all = 0.15;   ///< TV distance over all points
  double remission_tv_class = 0.25;  ///< TV distance per class of `tv_classes`
  std::vector<std::string> tv_classes{"car", "road", "sidewalk", "building", "vegetation", "terrain"};
  double zero_share = 0.10;         ///< |zero-return share difference| per class
  /// The zero-share check covers the non-ignored classes with at least this many real points.
  std::size_t zero_share_min_points = 1000;
};

/// One line of the realism check. `value` is empty when it cannot be computed (a class
/// without points on one side), which fails.
struct RealismCheck {
  std::string name;
  std::optional<double> value;
  double limit = 0;
  bool pass = false;
};

/// The checks of `thresholds` on simulated statistics against real ones (same projection
/// size; throws pcl_smac::Error otherwise, or for a class name the table does not know).
std::vector<RealismCheck> checkRealism(const RangeImageStatistics& real, const RangeImageStatistics& simulated,
                                       const ClassConfig& config, const RealismThresholds& thresholds = RealismThresholds());

}  // namespace pcl_smac::sim
