#include "pcl_smac/core/range/laser_fit.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "pcl_smac/core/error.h"
#include "pcl_smac/core/range/laser_runs.h"

namespace pcl_smac {
namespace {

constexpr double kDeg = 180.0 / M_PI;

struct Sample {
  float yaw, elevation_deg, range;
};

Eigen::Vector4d features(const Sample& s) {
  return {1.0, std::sin(s.yaw), std::cos(s.yaw), 1.0 / s.range};
}

// Least squares over the samples with |residual| <= limit (all when limit is infinite).
Eigen::Vector4d solve(const std::vector<Sample>& samples, const Eigen::Vector4d* previous, double limit) {
  Eigen::Matrix4d ata = Eigen::Matrix4d::Zero();
  Eigen::Vector4d atb = Eigen::Vector4d::Zero();
  for (const Sample& s : samples) {
    const Eigen::Vector4d f = features(s);
    if (previous && std::abs(f.dot(*previous) - s.elevation_deg) > limit) continue;
    ata += f * f.transpose();
    atb += f * s.elevation_deg;
  }
  ata.diagonal().array() += 1e-9;  // a laser that sees one range only still has a solution
  return ata.ldlt().solve(atb);
}

double stddev(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  double mean = 0.0, sq = 0.0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  for (double x : v) sq += (x - mean) * (x - mean);
  return std::sqrt(sq / static_cast<double>(v.size() - 1));
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

std::vector<double> quantiles(std::vector<double> values, int count) {
  std::vector<double> out;
  if (values.empty() || count < 1) return out;
  std::sort(values.begin(), values.end());
  const double last = static_cast<double>(values.size() - 1);
  for (int i = 0; i < count; ++i) {
    const double pos = count == 1 ? 0.0 : last * i / (count - 1);
    const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
    const std::size_t hi = std::min(lo + 1, values.size() - 1);
    out.push_back(values[lo] + (pos - static_cast<double>(lo)) * (values[hi] - values[lo]));
  }
  return out;
}

RemissionTransfer fitRemissionTransfer(const std::vector<double>& simulated, const std::vector<double>& real, int count,
                                       double parity) {
  RemissionTransfer t{quantiles(simulated, count), quantiles(real, count)};
  if (t.from.empty() || t.to.empty() || parity <= 0.0) return t;
  // In log terms the alternation adds parity^2 to the variance of the transferred remission.
  // The targets are the real quantiles drawn towards their log median so that their log
  // spread is the real one less parity^2; the spread from the interquartile range, so that a
  // dark tail does not hide the core's width; returns stored as 0 stay 0.
  constexpr double kPositive = 0.005;
  std::vector<double> logs;
  for (const double v : real)
    if (v >= kPositive) logs.push_back(std::log(v));
  if (logs.size() < 4) return t;
  const std::vector<double> q = quantiles(std::move(logs), 5);  // 0, 25, 50, 75, 100 %
  const double centre = q[2], sigma = (q[3] - q[1]) / 1.349;      // the normal's IQR in sigmas
  const double var = sigma * sigma;
  const double shrink = var > parity * parity ? std::sqrt((var - parity * parity) / var) : 0.0;
  for (double& v : t.to)
    if (v >= kPositive) v = std::clamp(std::exp(centre + shrink * (std::log(v) - centre)), 0.0, 1.0);
  return t;
}

double fitRangeNoise(const std::vector<Cloud>& scans, double max_range, double max_step) {
  std::vector<double> d2;
  for (const Cloud& cloud : scans)
    for (std::size_t i = 1; i + 1 < cloud.size(); ++i)
      if (const auto d = secondDifferenceAlongLaser(cloud, i, max_step, max_range)) d2.push_back(*d);
  if (d2.empty()) return 0.0;
  std::nth_element(d2.begin(), d2.begin() + static_cast<std::ptrdiff_t>(d2.size() / 2), d2.end());
  return d2[d2.size() / 2] / 1.6521;
}

int sectorOf(const pcl::PointXYZI& p, int sectors) {
  const double u = (std::atan2(p.y, p.x) + M_PI) / (2.0 * M_PI);
  return std::clamp(static_cast<int>(u * sectors), 0, sectors - 1);
}

LaserFit fitLasers(const std::vector<Cloud>& scans, int lasers, const std::vector<std::string>& names, int sectors) {
  if (lasers <= 0 || sectors <= 0) throw Error("fitLasers needs positive laser and sector counts");
  std::vector<std::vector<Sample>> samples(static_cast<std::size_t>(lasers));
  std::vector<std::vector<double>> steps(static_cast<std::size_t>(lasers));
  LaserFit fit;
  fit.sector_points.assign(static_cast<std::size_t>(lasers), std::vector<double>(static_cast<std::size_t>(sectors), 0.0));
  for (std::size_t k = 0; k < scans.size(); ++k) {
    const Cloud& cloud = scans[k];
    const std::vector<LaserRun> runs = splitLaserRuns(cloud);
    if (static_cast<int>(runs.size()) != lasers) {
      fit.skipped.push_back((k < names.size() ? names[k] : "scan " + std::to_string(k)) + ": " +
                            std::to_string(runs.size()) + " laser runs, not " + std::to_string(lasers));
      continue;
    }
    ++fit.scans_used;
    for (int l = 0; l < lasers; ++l) {
      float previous_yaw = 0.0f;
      for (std::size_t i = runs[l].begin; i < runs[l].end; ++i) {
        const auto& p = cloud[i];
        const float range = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
        if (!std::isfinite(range) || range < 0.5f) continue;
        const float yaw = std::atan2(p.y, p.x);
        samples[l].push_back({yaw, static_cast<float>(std::asin(p.z / range) * kDeg), range});
        fit.sector_points[l][sectorOf(p, sectors)] += 1.0;
        const float step = yaw - previous_yaw;
        if (i > runs[l].begin && step > 0.0f && step < 0.02f) steps[l].push_back(step);
        previous_yaw = yaw;
      }
    }
  }
  if (fit.scans_used == 0)
    throw Error("no scan splits into " + std::to_string(lasers) + " laser runs (are the points in laser order?)");
  for (int l = 0; l < lasers; ++l) {
    const std::vector<Sample>& s = samples[l];
    const Eigen::Vector4d first = solve(s, nullptr, 0.0);
    std::vector<double> residual;
    residual.reserve(s.size());
    for (const Sample& x : s) residual.push_back(features(x).dot(first) - x.elevation_deg);
    std::vector<double> abs_residual(residual.size());
    std::transform(residual.begin(), residual.end(), abs_residual.begin(), [](double r) { return std::abs(r); });
    const double sigma = 1.4826 * median(abs_residual);
    const Eigen::Vector4d c = solve(s, &first, std::max(3.0 * sigma, 1e-3));
    std::vector<double> raw, final_residual;
    for (const Sample& x : s) {
      raw.push_back(x.elevation_deg);
      final_residual.push_back(features(x).dot(c) - x.elevation_deg);
    }
    LaserGeometry g;
    g.elevation_deg = c[0];
    g.sin_deg = c[1];
    g.cos_deg = c[2];
    g.origin_z = c[3] / kDeg;  // d / r degrees = (180 / pi) z / r
    // The firing step: the median of the steps near the most common one (a missing return
    // doubles a step, and lasers that see much sky miss many).
    double step = 0.0;
    if (!steps[l].empty()) {
      std::vector<double> sorted = steps[l];
      std::sort(sorted.begin(), sorted.end());
      const double q25 = sorted[sorted.size() / 4];
      std::vector<double> single;
      for (double x : sorted)
        if (x > 0.5 * q25 && x < 1.5 * q25) single.push_back(x);
      step = median(single);
    }
    g.firings = step > 0.0 ? static_cast<int>(std::lround(2.0 * M_PI / step)) : 0;
    fit.lasers.push_back(g);
    fit.spread_deg.push_back(stddev(raw));
    fit.residual_deg.push_back(stddev(final_residual));
    fit.points_per_scan.push_back(static_cast<double>(s.size()) / fit.scans_used);
    for (double& n : fit.sector_points[l]) n /= fit.scans_used;
  }
  return fit;
}

std::vector<double> fitLaserRemissionGains(const std::vector<Cloud>& scans, int lasers, double max_azimuth) {
  if (lasers <= 0) throw Error("fitLaserRemissionGains needs a positive laser count");
  struct Return {
    float yaw, range, remission;
  };
  std::vector<std::vector<double>> log_ratio(static_cast<std::size_t>(lasers > 1 ? lasers - 1 : 0));
  int used = 0;
  for (const Cloud& cloud : scans) {
    const std::vector<LaserRun> runs = splitLaserRuns(cloud);
    if (static_cast<int>(runs.size()) != lasers) continue;
    ++used;
    std::vector<std::vector<Return>> by_laser(runs.size());
    for (std::size_t l = 0; l < runs.size(); ++l) {
      for (std::size_t i = runs[l].begin; i < runs[l].end; ++i) {
        const auto& p = cloud[i];
        const float range = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
        if (std::isfinite(range) && range > 0.5f && range < 30.0f && p.intensity > 0.02f)
          by_laser[l].push_back({std::atan2(p.y, p.x), range, p.intensity});
      }
      std::sort(by_laser[l].begin(), by_laser[l].end(), [](const Return& a, const Return& b) { return a.yaw < b.yaw; });
    }
    for (std::size_t l = 0; l + 1 < by_laser.size(); ++l) {
      const std::vector<Return>& below = by_laser[l + 1];
      for (const Return& a : by_laser[l]) {
        const auto it = std::lower_bound(below.begin(), below.end(), a.yaw,
                                         [](const Return& r, float yaw) { return r.yaw < yaw; });
        // The nearer in azimuth of the returns either side of a's azimuth.
        const Return* best = it != below.end() ? &*it : nullptr;
        if (it != below.begin() && (!best || a.yaw - (it - 1)->yaw <= best->yaw - a.yaw)) best = &*(it - 1);
        if (best && std::abs(best->yaw - a.yaw) < max_azimuth && std::abs(best->range - a.range) < 0.03f * a.range)
          log_ratio[l].push_back(std::log(static_cast<double>(a.remission) / best->remission));
      }
    }
  }
  if (used == 0) throw Error("no scan splits into " + std::to_string(lasers) + " laser runs (are the points in laser order?)");
  std::vector<double> log_gain(static_cast<std::size_t>(lasers), 0.0);
  for (std::size_t l = 0; l < log_ratio.size(); ++l)
    log_gain[l + 1] = log_gain[l] - (log_ratio[l].empty() ? 0.0 : median(log_ratio[l]));
  double mean = 0.0;
  for (double g : log_gain) mean += g / lasers;
  std::vector<double> gains;
  for (double g : log_gain) gains.push_back(std::exp(g - mean));
  return gains;
}

double fitRemissionParity(const std::vector<Cloud>& scans, const std::vector<LaserGeometry>& lasers) {
  double alternating = 0.0, plain = 0.0;
  std::size_t windows = 0;
  std::vector<double> segment;  // log remission of consecutive returns on one surface
  const auto add = [&]() {
    for (std::size_t j = 0; j + 4 < segment.size(); ++j) {
      const double* x = segment.data() + j;
      alternating += std::pow(x[1] - 0.5 * (x[0] + x[2]), 2);
      plain += std::pow(x[2] - 0.5 * (x[0] + x[4]), 2);
      ++windows;
    }
    segment.clear();
  };
  for (const Cloud& cloud : scans) {
    const std::vector<LaserRun> runs = splitLaserRuns(cloud);
    if (runs.size() != lasers.size()) continue;
    for (std::size_t l = 0; l < runs.size(); ++l) {
      if (lasers[l].firings <= 0) continue;
      const double step = 2.0 * M_PI / lasers[l].firings;
      double previous_yaw = 0.0, previous_range = 0.0;
      for (std::size_t i = runs[l].begin; i < runs[l].end; ++i) {
        const auto& p = cloud[i];
        const double range = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z), yaw = std::atan2(p.y, p.x);
        const bool usable = std::isfinite(range) && range > 0.5 && range < 30.0 && p.intensity > 0.02f;
        double d = yaw - previous_yaw;
        if (d < -M_PI) d += 2.0 * M_PI;
        const bool next = i > runs[l].begin && std::abs(d / step - 1.0) < 0.3 &&
                          std::abs(range - previous_range) < 0.01 * range;
        if (!(usable && next)) add();
        if (usable) segment.push_back(std::log(static_cast<double>(p.intensity)));
        previous_yaw = yaw;
        previous_range = range;
      }
      add();
    }
  }
  if (windows == 0) return 0.0;
  return std::sqrt(std::max(0.0, (alternating - plain) / static_cast<double>(windows) / 4.0));
}

}  // namespace pcl_smac
