#pragma once
/// \file sma.h
/// Sparse Multi-directional Attention at inference (paper eq. 4-5), in plain C++ on the
/// sparse BevGrid. For every occupied cell u it takes the centre of mass (eq. 4: the
/// plain mean of the occupied cells' mean positions, each cell counting once) of five
/// windows and mixes them with the softmax of five logits per cell (eq. 5):
///
///   C_f(u) = sum_d softmax(logits(u))_d * C_d(u),   d in W, E, N, S, C.
///
/// The windows, directions and parameters are those of sma_windows.h, which the network's
/// differentiable SMA (net/sma_torch.h) uses too, so the attention logits it learned mean
/// the same neighbourhoods here. See docs/clustering.md.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "pcl_smac/core/bev/bev_grid.h"
#include "pcl_smac/core/bev/sma_windows.h"

namespace pcl_smac {

/// The cells of every window: for cell c and direction d, the cell indices
/// `cells[begin[c * 5 + d] .. begin[c * 5 + d + 1])` (ascending along the window).
struct SmaWindows {
  std::vector<std::size_t> begin;   ///< cellCount * 5 + 1
  std::vector<std::uint32_t> cells; ///< window members
};

/// Lists the window members of every cell. Throws pcl_smac::Error for a bad kernel size.
SmaWindows smaWindows(const BevGrid& grid, int kernel_size);

/// Centres of mass of the five windows of every cell: cellCount x 5 x 2 floats
/// (x, y per direction, order W, E, N, S, C). O(cells * K * log cells).
std::vector<float> smaCentres(const BevGrid& grid, int kernel_size);

/// Mixes centres (n x 5 x 2) with the softmax of `logits` (n x 5); empty `logits` means
/// equal weights (each direction 1/5). Returns n x 2 attended positions C_f.
std::vector<float> smaAttend(const std::vector<float>& centres, const std::vector<float>& logits,
                             std::size_t n);

/// The whole SMA step: smaAttend(smaCentres(grid, K), logits). Returns cellCount x 2.
std::vector<float> sparseMultiDirectionalAttention(const BevGrid& grid, const std::vector<float>& logits,
                                                   const SmaParams& params = SmaParams());

/// SMA with a kernel size per cell (`cell_kernel`, cellCount entries): each cell gets the
/// attended position of sparseMultiDirectionalAttention with its own K (the windows still
/// hold every occupied cell); K = 0 means no attention, the cell keeps its mean position
/// C_bev. One SMA pass per distinct K >= 1. Throws pcl_smac::Error for a bad size or count.
std::vector<float> sparseMultiDirectionalAttention(const BevGrid& grid, const std::vector<float>& logits,
                                                   const std::vector<int>& cell_kernel);

}  // namespace pcl_smac
