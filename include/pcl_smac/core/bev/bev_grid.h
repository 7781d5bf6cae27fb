#pragma once
/// \file bev_grid.h
/// The sparse bird's-eye-view grid of the (shifted) foreground points (paper, Sec. III-A):
/// only occupied cells are stored. Cell (cx, cy) = (floor(x / cell_size), floor(y / cell_size)).
/// Per cell: the mean position of its points (C_bev), the mean of their features (the hash
/// table H_f) and its member points (H_i, item indices 0..n-1 that the caller maps to pixels).
/// Per point: its cell. See docs/clustering.md.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pcl_smac {

/// Integer coordinates of a BEV cell.
struct BevCellCoord {
  std::int32_t x = 0;
  std::int32_t y = 0;
  bool operator==(const BevCellCoord& o) const { return x == o.x && y == o.y; }
};

/// Sparse BEV grid of n items with 2D positions (and optionally F features each).
/// Cells are numbered 0..cellCount()-1 in ascending (y, x) order, so a row of the grid is
/// a contiguous range of cell indices (SMA uses that for its windows).
class BevGrid {
 public:
  BevGrid() = default;
  /// Builds the grid. `xy` holds 2n floats (x0, y0, x1, y1, ...); `features` holds n*F
  /// floats (row-major) or is null when `feature_dim` is 0. Items with a non-finite
  /// position are not put in any cell (pointCell() is -1 for them).
  /// Throws pcl_smac::Error when cell_size is not positive, a coordinate overflows the
  /// 32-bit cell index, or more than `max_cells` cells are occupied (0 = no limit; the
  /// check comes before the per-cell arrays are allocated).
  BevGrid(const float* xy, std::size_t n, float cell_size, const float* features = nullptr,
          int feature_dim = 0, std::size_t max_cells = 0);
  /// Convenience overload on vectors (`xy.size()` = 2n, `features.size()` = n*F or 0).
  BevGrid(const std::vector<float>& xy, float cell_size, const std::vector<float>& features = {},
          int feature_dim = 0, std::size_t max_cells = 0);

  float cellSize() const { return cell_size_; }
  std::size_t itemCount() const { return point_cell_.size(); }
  std::size_t cellCount() const { return coords_.size(); }
  int featureDim() const { return feature_dim_; }

  /// Integer coordinates of cell c.
  const BevCellCoord& coord(std::size_t c) const { return coords_[c]; }
  /// Mean x, y of the items of cell c (C_bev).
  float meanX(std::size_t c) const { return mean_xy_[2 * c]; }
  float meanY(std::size_t c) const { return mean_xy_[2 * c + 1]; }
  /// All cell means, 2 per cell (x, y), in cell order.
  const std::vector<float>& meanPositions() const { return mean_xy_; }
  /// Mean features of cell c (H_f): featureDim() floats.
  const float* meanFeatures(std::size_t c) const { return mean_features_.data() + c * feature_dim_; }
  /// All cell features, n_cells x F row-major (the input of SMA's attention MLP).
  const std::vector<float>& meanFeatureMatrix() const { return mean_features_; }
  /// Number of items in cell c.
  std::size_t memberCount(std::size_t c) const { return member_begin_[c + 1] - member_begin_[c]; }
  /// Items of cell c (H_i): pointer to memberCount(c) item indices, ascending.
  const std::uint32_t* members(std::size_t c) const { return members_.data() + member_begin_[c]; }
  /// Cell of item i, or -1 when the item was not gridded (non-finite position).
  std::int32_t pointCell(std::size_t i) const { return point_cell_[i]; }
  const std::vector<std::int32_t>& pointCells() const { return point_cell_; }
  /// Index of the cell at (x, y), or -1 when that cell is empty. O(log cells).
  std::int32_t findCell(std::int32_t x, std::int32_t y) const;
  /// Cell coordinates of a metric position.
  BevCellCoord cellOf(float x, float y) const;

  /// Spreads per-cell values to the items: out[i] = cell_values[pointCell(i)], or
  /// `empty` for items in no cell.
  template <typename T>
  std::vector<T> toItems(const std::vector<T>& cell_values, T empty = T()) const {
    std::vector<T> out(point_cell_.size(), empty);
    for (std::size_t i = 0; i < out.size(); ++i)
      if (point_cell_[i] >= 0) out[i] = cell_values[point_cell_[i]];
    return out;
  }

 private:
  void build(const float* xy, std::size_t n, float cell_size, const float* features, int feature_dim,
             std::size_t max_cells);
  float cell_size_ = 0.5f;
  int feature_dim_ = 0;
  std::vector<BevCellCoord> coords_;      // per cell, ascending (y, x)
  std::vector<float> mean_xy_;            // per cell, 2
  std::vector<float> mean_features_;      // per cell, F
  std::vector<std::size_t> member_begin_; // CSR, cells + 1
  std::vector<std::uint32_t> members_;    // CSR items
  std::vector<std::int32_t> point_cell_;  // per item
};

}  // namespace pcl_smac
