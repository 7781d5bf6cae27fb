#include "pcl_smac/sim/scan_statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <utility>

#include "pcl_smac/core/error.h"
#include "pcl_smac/core/class_config.h"

namespace pcl_smac::sim {

ScanStatistics::ScanStatistics(double bin_width, int bins)
    : bin_width_(bin_width), range_hist_(static_cast<std::size_t>(std::max(1, bins)), 0) {
  if (!(bin_width > 0.0)) throw Error("range histogram bin width must be positive");
}

void ScanStatistics::add(const Cloud& cloud, const std::vector<std::uint32_t>& labels, const ClassConfig& config) {
  if (cloud.size() != labels.size())
    throw Error("scan statistics: " + std::to_string(cloud.size()) + " points but " + std::to_string(labels.size()) +
                " labels");
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::size_t> things;
  std::set<int> present;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const auto& p = cloud[i];
    const std::uint32_t raw = semanticOf(labels[i]);
    ++raw_counts_[raw];
    // Non-finite points (NaN / Inf from a driver) have no remission or range to count.
    if (std::isfinite(p.intensity)) {
      remission_sum_[raw] += p.intensity;
      ++remission_count_[raw];
    }
    const int train = config.toTrain(raw);
    ++train_counts_[train];
    present.insert(train);
    if (train >= 0 && config.isThing(train) && instanceOf(labels[i]) > 0) ++things[{raw, instanceOf(labels[i])}];
    const double r = std::sqrt(static_cast<double>(p.x) * p.x + static_cast<double>(p.y) * p.y + static_cast<double>(p.z) * p.z);
    // Clamp in floating point: casting a NaN, Inf or huge bin number to an integer is UB.
    const double bin = r / bin_width_;
    const double last = static_cast<double>(range_hist_.size() - 1);
    if (std::isfinite(bin)) ++range_hist_[static_cast<std::size_t>(std::clamp(bin, 0.0, last))];
  }
  for (int t : present) ++train_scans_[t];
  points_per_scan_.push_back(labels.size());
  things_per_scan_.push_back(things.size());
  for (const auto& kv : things) thing_points_.push_back(kv.second);
  total_points_ += labels.size();
}

std::map<std::uint32_t, double> ScanStatistics::meanRemission() const {
  std::map<std::uint32_t, double> out;
  for (const auto& kv : remission_count_) out[kv.first] = remission_sum_.at(kv.first) / static_cast<double>(kv.second);
  return out;
}

double quantile(std::vector<std::size_t> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const auto k = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1) + 0.5);
  return static_cast<double>(values[k]);
}

Histogram::Histogram(double width, int bins) : width_(width) {
  if (!(width > 0.0) || !std::isfinite(width)) throw Error("histogram bin width must be positive");
  if (bins < 1) throw Error("a histogram needs at least one bin");
  counts_.assign(static_cast<std::size_t>(bins), 0);
}

void Histogram::add(double value) {
  if (!std::isfinite(value)) return;
  // Clamp in floating point before the cast (a huge bin number cast to an integer is UB).
  const double bin = std::floor(value / width_ + 1e-3);
  ++counts_[static_cast<std::size_t>(std::clamp(bin, 0.0, static_cast<double>(counts_.size() - 1)))];
  ++total_;
}

void Histogram::add(const Histogram& other) {
  if (other.counts_.size() != counts_.size() || other.width_ != width_)
    throw Error("histograms of different shapes cannot be added");
  for (std::size_t k = 0; k < counts_.size(); ++k) counts_[k] += other.counts_[k];
  total_ += other.total_;
}

std::optional<double> totalVariation(const Histogram& a, const Histogram& b) {
  if (a.counts().size() != b.counts().size() || a.width() != b.width())
    throw Error("total variation: the histograms have different bins");
  if (a.total() == 0 || b.total() == 0) return std::nullopt;
  double sum = 0.0;
  for (std::size_t k = 0; k < a.counts().size(); ++k)
    sum += std::abs(static_cast<double>(a.counts()[k]) / a.total() - static_cast<double>(b.counts()[k]) / b.total());
  return 0.5 * sum;
}

std::vector<LaserElevation> laserElevations(const Cloud& cloud, const std::vector<LaserRun>& runs) {
  std::vector<LaserElevation> out(runs.size());
  std::vector<double> el;
  for (std::size_t l = 0; l < runs.size(); ++l) {
    el.clear();
    for (std::size_t i = runs[l].begin; i < runs[l].end && i < cloud.size(); ++i) {
      const auto& p = cloud[i];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
      const double xy = std::hypot(static_cast<double>(p.x), static_cast<double>(p.y));
      if (xy > 0.0 || p.z != 0.0f) el.push_back(std::atan2(static_cast<double>(p.z), xy) * 180.0 / M_PI);
    }
    if (el.empty()) continue;
    double sum = 0.0, sq = 0.0;
    for (double e : el) sum += e;
    const double mean = sum / static_cast<double>(el.size());
    for (double e : el) sq += (e - mean) * (e - mean);
    const auto mid = el.begin() + static_cast<std::ptrdiff_t>(el.size() / 2);
    std::nth_element(el.begin(), mid, el.end());
    double median = *mid;
    if (el.size() % 2 == 0) median = 0.5 * (median + *std::max_element(el.begin(), mid));
    out[l] = {median, std::sqrt(sq / static_cast<double>(el.size())), el.size()};
  }
  return out;
}

namespace {

double medianOf(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

LaserSeam laserSeam(const Cloud& cloud, const LaserRun& run, std::size_t window) {
  // The finite returns of the run, in order, by horizontal range and azimuth.
  std::vector<double> flat, yaw;
  for (std::size_t i = run.begin; i < run.end && i < cloud.size(); ++i) {
    const auto& p = cloud[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    flat.push_back(std::hypot(static_cast<double>(p.x), static_cast<double>(p.y)));
    yaw.push_back(std::atan2(static_cast<double>(p.y), static_cast<double>(p.x)));
  }
  LaserSeam seam;
  if (window == 0 || flat.size() < 4 * window) return seam;
  std::size_t wrap = 0;  // the first return past the wrap at +-pi
  for (std::size_t i = 1; i < flat.size(); ++i)
    if (yaw[i - 1] > M_PI / 2 && yaw[i] < -M_PI / 2) wrap = i;
  if (wrap < window || wrap + window > flat.size()) return seam;
  const auto median = [&](std::size_t from) {
    return medianOf(std::vector<double>(flat.begin() + static_cast<std::ptrdiff_t>(from),
                                        flat.begin() + static_cast<std::ptrdiff_t>(from + window)));
  };
  seam.ahead_m = median(0) - median(flat.size() - window);
  seam.behind_m = median(wrap - window) - median(wrap);
  seam.valid = true;
  return seam;
}

RangeImageStatistics::RangeImageStatistics(const SensorParams& projection, RangeImageStatisticsOptions options)
    : projection_(projection),
      options_(options),
      all_remission_(options.all_remission_bin, static_cast<int>(std::ceil(1.0 / options.all_remission_bin - 1e-9))) {
  projection.validate();
  if (options_.lasers <= 0) options_.lasers = projection.height;
  if (!(options_.class_remission_bin > 0.0) || !(options_.drop_bin_width > 0.0) || options_.drop_bins < 1 ||
      options_.drop_max_gap < 1 || !(options_.drop_range_tolerance >= 0.0) ||
      !(options_.remission_range_bin_width > 0.0) || options_.remission_range_bins < 1)
    throw Error("range image statistics: bad options (bins and gaps must be positive)");
  row_occupied_.assign(static_cast<std::size_t>(projection.height), 0);
  const auto lasers = static_cast<std::size_t>(options_.lasers);
  median_sum_.assign(lasers, 0.0);
  std_sum_.assign(lasers, 0.0);
  laser_points_.assign(lasers, 0);
  laser_count_.assign(lasers, 0);
  ray_drop_.assign(static_cast<std::size_t>(options_.drop_bins), RayDropBin{});
  range_remission_.assign(static_cast<std::size_t>(options_.remission_range_bins), all_remission_);
}

void RangeImageStatistics::add(const Cloud& cloud, const std::vector<std::uint32_t>& labels, const ClassConfig& config) {
  if (!labels.empty() && labels.size() != cloud.size())
    throw Error("range image statistics: " + std::to_string(cloud.size()) + " points but " +
                std::to_string(labels.size()) + " labels");
  RangeImage image = projection_.project(cloud);
  for (int r = 0; r < image.height; ++r)
    for (int c = 0; c < image.width; ++c) row_occupied_[static_cast<std::size_t>(r)] += image.occupied(r, c);
  std::vector<int> point_train(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) point_train[i] = config.toTrain(semanticOf(labels[i]));
  addRayDrop(image, point_train);
  if (!labels.empty()) addNeighbourCorrelation(image, point_train);

  const std::vector<LaserRun> runs = splitLaserRuns(cloud);
  if (runs.size() == static_cast<std::size_t>(options_.lasers)) {
    const std::vector<LaserElevation> el = sim::laserElevations(cloud, runs);
    for (std::size_t l = 0; l < el.size(); ++l) {
      if (el[l].points == 0) continue;
      median_sum_[l] += el[l].median_deg;
      std_sum_[l] += el[l].std_deg;
      laser_points_[l] += el[l].points;
      ++laser_count_[l];
    }
    std::vector<double> ahead, behind;
    for (std::size_t l = runs.size() - runs.size() / 4; l < runs.size(); ++l) {
      const LaserSeam seam = laserSeam(cloud, runs[l]);
      if (!seam.valid) continue;
      ahead.push_back(seam.ahead_m);
      behind.push_back(seam.behind_m);
    }
    if (!ahead.empty()) seams_.push_back({medianOf(ahead), medianOf(behind)});
    ++laser_scans_;
  }

  const double scale = projection_.sensor().intensity_scale;
  const int class_bins = static_cast<int>(std::ceil(1.0 / options_.class_remission_bin - 1e-9));
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const double v = static_cast<double>(cloud[i].intensity) * scale;
    if (!std::isfinite(v)) continue;
    all_remission_.add(v);
    const double range = cloud[i].getVector3fMap().cast<double>().norm();
    if (std::isfinite(range)) {
      const auto bin = static_cast<std::size_t>(std::min<double>(range / options_.remission_range_bin_width,
                                                                 options_.remission_range_bins - 1));
      range_remission_[bin].add(v);
    }
    if (labels.empty()) continue;
    const int train = config.toTrain(semanticOf(labels[i]));
    if (train < 0) continue;
    auto it = class_remission_.find(train);
    if (it == class_remission_.end())
      it = class_remission_.emplace(train, Histogram(options_.class_remission_bin, class_bins)).first;
    it->second.add(v);
    if (v < options_.zero_remission) ++class_zero_[train];
  }
  if (scans_ == 0) first_image_ = std::move(image);
  ++scans_;
  labelled_scans_ += !labels.empty();
}

double NeighbourCorrelation::value() const {
  if (n < 2) return 0.0;
  const double va = saa - sa * sa / n, vb = sbb - sb * sb / n, cov = sab - sa * sb / n;
  return va > 0 && vb > 0 ? cov / std::sqrt(va * vb) : 0.0;
}

std::map<int, double> RangeImageStatistics::classNeighbourCorrelation() const {
  std::map<int, double> out;
  for (const auto& [train, sums] : class_neighbours_) out[train] = sums.value();
  return out;
}

std::map<int, double> RangeImageStatistics::classVerticalNeighbourCorrelation() const {
  std::map<int, double> out;
  for (const auto& [train, sums] : class_vertical_neighbours_) out[train] = sums.value();
  return out;
}

void RangeImageStatistics::addNeighbourCorrelation(const RangeImage& image, const std::vector<int>& point_train) {
  // Pixels a and b of one class whose ranges agree: one surface.
  const auto add = [&](std::map<int, NeighbourCorrelation>& sums, std::size_t a, std::size_t b) {
    const std::int32_t p = image.pixel_point[a], q = image.pixel_point[b];
    if (p < 0 || q < 0) return;
    const int train = point_train[static_cast<std::size_t>(p)];
    if (train < 0 || train != point_train[static_cast<std::size_t>(q)]) return;
    const double ra = image.range[a], rb = image.range[b];
    if (std::abs(ra - rb) > options_.drop_range_tolerance * 0.5 * (ra + rb)) return;
    sums[train].add(image.remission[a], image.remission[b]);
  };
  for (int r = 0; r < image.height; ++r)
    for (int c = 0; c < image.width; ++c) {
      if (c + 1 < image.width) add(class_neighbours_, image.index(r, c), image.index(r, c + 1));
      if (r + 1 < image.height) add(class_vertical_neighbours_, image.index(r, c), image.index(r + 1, c));
    }
}

void RangeImageStatistics::addRayDrop(const RangeImage& image, const std::vector<int>& point_train) {
  const double last = static_cast<double>(ray_drop_.size() - 1);
  auto bin = [&](double range) -> RayDropBin& {
    return ray_drop_[static_cast<std::size_t>(std::clamp(std::floor(range / options_.drop_bin_width), 0.0, last))];
  };
  // The train class of a pixel's point, -1 for an unlabelled scan.
  auto trainAt = [&](int row, int col) {
    const std::int32_t p = image.pixel_point[image.index(row, col)];
    return p >= 0 && static_cast<std::size_t>(p) < point_train.size() ? point_train[static_cast<std::size_t>(p)] : -1;
  };
  std::vector<int> valid;
  for (int r = 0; r < image.height; ++r) {
    valid.clear();
    for (int c = 0; c < image.width; ++c)
      if (image.occupied(r, c)) valid.push_back(c);
    for (std::size_t k = 0; k < valid.size(); ++k) {
      const double r1 = image.range[image.index(r, valid[k])];
      ++bin(r1).returned;
      const int t1 = trainAt(r, valid[k]);
      if (t1 >= 0) ++class_ray_drop_[t1].returned;
      // The next valid pixel of the row, cyclically (the image wraps in azimuth).
      const int next = k + 1 < valid.size() ? valid[k + 1] : valid.front() + image.width;
      const int gap = next - valid[k] - 1;
      if (gap < 1 || gap > options_.drop_max_gap) continue;
      const double r2 = image.range[image.index(r, next % image.width)];
      if (std::abs(r1 - r2) > options_.drop_range_tolerance * std::max(r1, r2)) continue;
      bin(0.5 * (r1 + r2)).dropped += static_cast<std::size_t>(gap);
      const int t = r1 <= r2 ? t1 : trainAt(r, next % image.width);
      if (t >= 0) class_ray_drop_[t].dropped += static_cast<std::size_t>(gap);
    }
  }
}

std::vector<double> RangeImageStatistics::rowFill() const {
  std::vector<double> out(row_occupied_.size(), 0.0);
  if (scans_ == 0) return out;
  const double per_row = static_cast<double>(scans_) * projection_.sensor().width;
  for (std::size_t r = 0; r < out.size(); ++r) out[r] = static_cast<double>(row_occupied_[r]) / per_row;
  return out;
}

double RangeImageStatistics::pixelFill() const {
  const std::vector<double> rows = rowFill();
  double sum = 0.0;
  for (double f : rows) sum += f;
  return rows.empty() ? 0.0 : sum / static_cast<double>(rows.size());
}

std::vector<LaserElevation> RangeImageStatistics::laserElevations() const {
  std::vector<LaserElevation> out(median_sum_.size());
  for (std::size_t l = 0; l < out.size(); ++l)
    if (laser_count_[l] > 0) {
      const double n = static_cast<double>(laser_count_[l]);
      out[l] = {median_sum_[l] / n, std_sum_[l] / n, laser_points_[l]};
    }
  return out;
}

std::map<int, double> RangeImageStatistics::zeroRemissionShare() const {
  std::map<int, double> out;
  for (const auto& [train, hist] : class_remission_) {
    const auto it = class_zero_.find(train);
    out[train] = hist.total() ? static_cast<double>(it == class_zero_.end() ? 0 : it->second) / hist.total() : 0.0;
  }
  return out;
}

namespace {

int trainIdByName(const ClassConfig& config, const std::string& name) {
  for (int t = 0; t < config.numClasses(); ++t)
    if (config.trainName(t) == name) return t;
  throw Error("realism check: no class named '" + name + "' in " + config.source());
}

RealismCheck check(std::string name, std::optional<double> value, double limit) {
  return {std::move(name), value, limit, value && *value <= limit};
}

}  // namespace

std::vector<RealismCheck> checkRealism(const RangeImageStatistics& real, const RangeImageStatistics& simulated,
                                       const ClassConfig& config, const RealismThresholds& thresholds) {
  const SensorParams &a = real.projection().sensor(), &b = simulated.projection().sensor();
  if (a.height != b.height || a.width != b.width)
    throw Error("realism check: the real (" + std::to_string(a.height) + " x " + std::to_string(a.width) +
                ") and simulated (" + std::to_string(b.height) + " x " + std::to_string(b.width) +
                ") range images differ in size");
  std::vector<RealismCheck> out;
  const std::vector<double> fr = real.rowFill(), fs = simulated.rowFill();
  double sum = 0.0, worst = 0.0;
  std::size_t worst_row = 0;
  for (std::size_t r = 0; r < fr.size(); ++r) {
    const double d = std::abs(fr[r] - fs[r]);
    sum += d;
    if (d > worst) worst = d, worst_row = r;
  }
  const bool both = real.scans() > 0 && simulated.scans() > 0;
  const auto when = [both](double v) { return both ? std::optional<double>(v) : std::nullopt; };
  out.push_back(check("row fill: mean |real - simulated| over the rows", when(sum / static_cast<double>(fr.size())),
                      thresholds.row_fill_mean_abs));
  out.push_back(check("row fill: largest |real - simulated| (row " + std::to_string(worst_row) + ")", when(worst),
                      thresholds.row_fill_max_abs));
  out.push_back(check("pixel fill: |real - simulated|", when(std::abs(real.pixelFill() - simulated.pixelFill())),
                      thresholds.pixel_fill));
  out.push_back(check("remission TV distance, all points", totalVariation(real.remission(), simulated.remission()),
                      thresholds.remission_tv_all));
  const auto& rc = real.classRemission();
  const auto& sc = simulated.classRemission();
  for (const std::string& name : thresholds.tv_classes) {
    const int t = trainIdByName(config, name);
    const auto ri = rc.find(t), si = sc.find(t);
    std::optional<double> tv;
    if (ri != rc.end() && si != sc.end()) tv = totalVariation(ri->second, si->second);
    out.push_back(check("remission TV distance, " + name, tv, thresholds.remission_tv_class));
  }
  const auto zr = real.zeroRemissionShare(), zs = simulated.zeroRemissionShare();
  for (const auto& [t, hist] : rc) {
    if (config.isIgnored(t) || hist.total() < thresholds.zero_share_min_points) continue;
    const auto it = zs.find(t);
    std::optional<double> d;
    if (it != zs.end()) d = std::abs(zr.at(t) - it->second);
    out.push_back(check("zero-remission share, " + config.trainName(t) + ": |real - simulated|", d, thresholds.zero_share));
  }
  return out;
}

}  // namespace pcl_smac::sim
