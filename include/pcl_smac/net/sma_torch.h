#pragma once
/// \file sma_torch.h
/// Differentiable Sparse Multi-directional Attention (paper eq. 4-5) for training, and its
/// non-differentiable bookkeeping (BEV cells, neighbour lists).
///
/// Cells: cell = floor(xy / cell_size) of the shifted positions (as the core BevGrid
/// does). C_bev of a cell is the mean shifted position of its points, H_f the mean of
/// their features. The windows, directions and parameters are the core's
/// (core/bev/sma_windows.h), so inference sees the neighbourhoods training saw. Each centre
/// of mass averages the occupied cells of its window (the cell itself is always among them).

#include <cstdint>
#include <vector>

#include <torch/torch.h>

#include "pcl_smac/core/bev/sma_windows.h"

namespace pcl_smac::net {

/// Occupied BEV cells of a set of points, grouped per scan of a batch.
struct BevCells {
  int64_t count = 0;                 ///< n occupied cells
  std::vector<int64_t> point_cell;   ///< per input point: its cell
  std::vector<int32_t> cell_batch;   ///< per cell: batch item
  std::vector<int32_t> cell_ix, cell_iy;  ///< per cell: integer indices
  torch::Tensor neighbours;          ///< n x kSmaDirections x L int64, padded with n (a zero row)
  torch::Tensor neighbour_mask;      ///< n x kSmaDirections x L float (1 = occupied neighbour)
};

/// Builds cells and neighbour lists from positions (M x 2, metres, used without
/// gradient) and the batch item of each point.
BevCells buildBevCells(const torch::Tensor& positions, const std::vector<int32_t>& batch,
                       const SmaParams& params);

/// Mean of `values` (M x D) per cell: n x D (differentiable in `values`).
torch::Tensor cellMean(const torch::Tensor& values, const BevCells& cells);

/// The five centres of mass (eq. 4) of every cell: n x 5 x 2, from the cell positions
/// C_bev (n x 2).
torch::Tensor centresOfMass(const torch::Tensor& cell_positions, const BevCells& cells);

/// Eq. 5: attended positions C_f = sum_d softmax(logits)_d * C_d. centres: n x 5 x 2,
/// logits: n x 5. Returns n x 2.
torch::Tensor attendedPositions(const torch::Tensor& centres, const torch::Tensor& logits);

}  // namespace pcl_smac::net
