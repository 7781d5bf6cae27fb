#include "pcl_smac/sim/shape_statistics.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "pcl_smac/core/error.h"
#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/range/laser_runs.h"

namespace pcl_smac::sim {

ClassShapeStatistics::ClassShapeStatistics(const SensorParams& projection, ShapeStatisticsOptions options)
    : projection_(projection), options_(options) {
  if (!(options_.height_bin > 0.0) || options_.height_bins < 1 || !(options_.verticality_bin > 0.0) ||
      !(options_.roughness_bin > 0.0) || options_.roughness_bins < 1 || !(options_.range_tolerance > 0.0) ||
      options_.min_neighbours < 3 || options_.min_neighbours > 9 || !(options_.distance_bin > 0.0) ||
      options_.distance_bins < 1 || !(options_.along_laser_bin > 0.0) || options_.along_laser_bins < 1 ||
      !(options_.along_laser_max_range > 0.0) || !(options_.along_laser_max_step_deg > 0.0))
    throw Error("shape statistics: bad options (bins must be positive, 3 to 9 neighbours)");
}

ClassShapeStatistics::Shape& ClassShapeStatistics::shapeOf(int train) {
  auto it = classes_.find(train);
  if (it == classes_.end()) {
    const int vertical_bins = static_cast<int>(std::ceil(1.0 / options_.verticality_bin - 1e-9));
    it = classes_
             .emplace(train, Shape{Histogram(options_.height_bin, options_.height_bins),
                                   Histogram(options_.verticality_bin, vertical_bins),
                                   Histogram(options_.roughness_bin, options_.roughness_bins),
                                   Histogram(options_.distance_bin, options_.distance_bins),
                                   Histogram(options_.along_laser_bin, options_.along_laser_bins)})
             .first;
  }
  return it->second;
}

void ClassShapeStatistics::add(const Cloud& cloud, const std::vector<std::uint32_t>& labels, const ClassConfig& config) {
  if (labels.empty()) return;
  if (labels.size() != cloud.size())
    throw Error("shape statistics: " + std::to_string(cloud.size()) + " points but " + std::to_string(labels.size()) +
                " labels");
  const RangeImage image = projection_.project(cloud);
  const double ground = projection_.sensor().mount_height;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const int train = config.toTrain(semanticOf(labels[i]));
    if (train < 0 || !std::isfinite(cloud[i].z)) continue;
    Shape& shape = shapeOf(train);
    shape.height.add(cloud[i].z + ground - options_.height_min);
    shape.distance.add(std::hypot(static_cast<double>(cloud[i].x), static_cast<double>(cloud[i].y)));
  }
  // Along a laser: consecutive points of one class, close in azimuth.
  const double max_step = options_.along_laser_max_step_deg * M_PI / 180.0;
  for (std::size_t i = 1; i + 1 < cloud.size(); ++i) {
    const std::uint32_t semantic = semanticOf(labels[i]);
    if (semanticOf(labels[i - 1]) != semantic || semanticOf(labels[i + 1]) != semantic) continue;
    const int train = config.toTrain(semantic);
    if (train < 0) continue;
    if (const auto d = secondDifferenceAlongLaser(cloud, i, max_step, options_.along_laser_max_range))
      shapeOf(train).along_laser.add(*d);
  }
  Eigen::Vector3d pts[9];
  for (int r = 0; r < image.height; ++r)
    for (int c = 0; c < image.width; ++c) {
      const std::int32_t p = image.pixel_point[image.index(r, c)];
      if (p < 0) continue;
      const int train = config.toTrain(semanticOf(labels[static_cast<std::size_t>(p)]));
      if (train < 0) continue;
      const double r0 = image.range[image.index(r, c)];
      int n = 0;
      for (int dr = -1; dr <= 1; ++dr)
        for (int dc = -1; dc <= 1; ++dc) {
          const int rr = r + dr, cc = (c + dc + image.width) % image.width;  // cyclic in azimuth
          if (rr < 0 || rr >= image.height || !image.occupied(rr, cc)) continue;
          const std::size_t k = image.index(rr, cc);
          if (std::abs(image.range[k] - r0) > options_.range_tolerance * r0) continue;
          pts[n++] = Eigen::Vector3d(image.xyz[3 * k], image.xyz[3 * k + 1], image.xyz[3 * k + 2]);
        }
      if (n < options_.min_neighbours) continue;
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (int k = 0; k < n; ++k) mean += pts[k];
      mean /= n;
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      for (int k = 0; k < n; ++k) cov += (pts[k] - mean) * (pts[k] - mean).transpose();
      cov /= n;
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
      if (eig.info() != Eigen::Success) continue;
      // A window whose points lie on a line (one row of a far surface) has no plane.
      if (eig.eigenvalues()(1) < 1e-12) continue;
      Shape& shape = shapeOf(train);
      shape.verticality.add(std::abs(eig.eigenvectors().col(0).z()));
      shape.roughness.add(std::sqrt(std::max(0.0, eig.eigenvalues()(0))));
    }
}

std::optional<double> histogramQuantile(const Histogram& h, double q, double offset) {
  if (h.total() == 0) return std::nullopt;
  const double target = std::clamp(q, 0.0, 1.0) * static_cast<double>(h.total());
  std::size_t seen = 0;
  for (std::size_t k = 0; k < h.counts().size(); ++k) {
    seen += h.counts()[k];
    if (static_cast<double>(seen) >= target && seen > 0) return offset + (static_cast<double>(k) + 0.5) * h.width();
  }
  return offset + (static_cast<double>(h.counts().size()) - 0.5) * h.width();
}

}  // namespace pcl_smac::sim
