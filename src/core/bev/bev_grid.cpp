#include "pcl_smac/core/bev/bev_grid.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "pcl_smac/core/error.h"

namespace pcl_smac {
namespace {

// Sortable key of a cell: ascending (y, x) as unsigned 64-bit.
inline std::uint64_t cellKey(std::int32_t x, std::int32_t y) {
  const std::uint64_t ux = static_cast<std::uint32_t>(x) ^ 0x80000000u;
  const std::uint64_t uy = static_cast<std::uint32_t>(y) ^ 0x80000000u;
  return (uy << 32) | ux;
}

std::int32_t toCellIndex(float v, float cell_size) {
  const double c = std::floor(static_cast<double>(v) / cell_size);
  if (c < -2147483647.0 || c > 2147483647.0)
    throw Error("BevGrid: coordinate " + std::to_string(v) + " is outside the representable grid");
  return static_cast<std::int32_t>(c);
}

}  // namespace

BevGrid::BevGrid(const std::vector<float>& xy, float cell_size, const std::vector<float>& features,
                 int feature_dim, std::size_t max_cells) {
  if (xy.size() % 2 != 0) throw Error("BevGrid: xy must hold 2 floats per item");
  if (feature_dim > 0 && features.size() != xy.size() / 2 * static_cast<std::size_t>(feature_dim))
    throw Error("BevGrid: features must hold feature_dim floats per item");
  build(xy.data(), xy.size() / 2, cell_size, features.empty() ? nullptr : features.data(), feature_dim, max_cells);
}

BevGrid::BevGrid(const float* xy, std::size_t n, float cell_size, const float* features, int feature_dim,
                 std::size_t max_cells) {
  build(xy, n, cell_size, features, feature_dim, max_cells);
}

void BevGrid::build(const float* xy, std::size_t n, float cell_size, const float* features, int feature_dim,
                    std::size_t max_cells) {
  cell_size_ = cell_size;
  feature_dim_ = feature_dim;
  if (!(cell_size > 0.0f) || !std::isfinite(cell_size)) throw Error("BevGrid: cell size must be positive");
  // No items need no features (a scan with no thing pixel still has feature_dim > 0).
  if (feature_dim < 0 || (feature_dim > 0 && features == nullptr && n > 0))
    throw Error("BevGrid: features missing for feature_dim " + std::to_string(feature_dim));
  point_cell_.assign(n, -1);
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed;
  keyed.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const float x = xy[2 * i], y = xy[2 * i + 1];
    if (!std::isfinite(x) || !std::isfinite(y)) continue;
    keyed.emplace_back(cellKey(toCellIndex(x, cell_size), toCellIndex(y, cell_size)),
                       static_cast<std::uint32_t>(i));
  }
  std::sort(keyed.begin(), keyed.end());
  if (max_cells > 0) {
    std::size_t occupied = 0;
    for (std::size_t k = 0; k < keyed.size(); ++k) occupied += k == 0 || keyed[k].first != keyed[k - 1].first;
    if (occupied > max_cells)
      throw Error("BEV grid: " + std::to_string(occupied) + " occupied cells of " + std::to_string(cell_size) +
                  " m exceed the limit of " + std::to_string(max_cells) +
                  " (InstanceParams::max_bev_cells, pipeline YAML key 'max_bev_cells')");
  }

  members_.resize(keyed.size());
  member_begin_.clear();
  member_begin_.reserve(keyed.size() / 2 + 2);
  for (std::size_t k = 0; k < keyed.size(); ++k) {
    if (k == 0 || keyed[k].first != keyed[k - 1].first) {
      member_begin_.push_back(k);
      const std::uint32_t i = keyed[k].second;
      coords_.push_back(cellOf(xy[2 * i], xy[2 * i + 1]));
    }
    members_[k] = keyed[k].second;
    point_cell_[keyed[k].second] = static_cast<std::int32_t>(coords_.size() - 1);
  }
  member_begin_.push_back(keyed.size());

  const std::size_t cells = coords_.size();
  mean_xy_.assign(cells * 2, 0.0f);
  mean_features_.assign(cells * static_cast<std::size_t>(feature_dim), 0.0f);
  std::vector<double> acc(2 + feature_dim);
  for (std::size_t c = 0; c < cells; ++c) {
    std::fill(acc.begin(), acc.end(), 0.0);
    for (std::size_t k = member_begin_[c]; k < member_begin_[c + 1]; ++k) {
      const std::size_t i = members_[k];
      acc[0] += xy[2 * i];
      acc[1] += xy[2 * i + 1];
      for (int f = 0; f < feature_dim; ++f) acc[2 + f] += features[i * feature_dim + f];
    }
    const double inv = 1.0 / static_cast<double>(member_begin_[c + 1] - member_begin_[c]);
    mean_xy_[2 * c] = static_cast<float>(acc[0] * inv);
    mean_xy_[2 * c + 1] = static_cast<float>(acc[1] * inv);
    for (int f = 0; f < feature_dim; ++f)
      mean_features_[c * feature_dim + f] = static_cast<float>(acc[2 + f] * inv);
  }
}

BevCellCoord BevGrid::cellOf(float x, float y) const {
  return {toCellIndex(x, cell_size_), toCellIndex(y, cell_size_)};
}

std::int32_t BevGrid::findCell(std::int32_t x, std::int32_t y) const {
  const std::uint64_t key = cellKey(x, y);
  const auto it = std::lower_bound(coords_.begin(), coords_.end(), key,
                                   [](const BevCellCoord& c, std::uint64_t k) { return cellKey(c.x, c.y) < k; });
  if (it == coords_.end() || !(*it == BevCellCoord{x, y})) return -1;
  return static_cast<std::int32_t>(it - coords_.begin());
}

}  // namespace pcl_smac
