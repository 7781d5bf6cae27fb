#pragma once
/// \file sma.h
/// Sparse Multi-directional Attention at inference (paper eq. 4-5), in plain C++ on the
/// sparse BevGrid. For every occupied cell u it takes the centre of mass (eq. 4: the
/// plain mean of the occupied cells' mean positions, each cell counting once) of five
/// windows and mixes them with the softmax of five logits per cell (eq. 5):
///
///   C_f(u) = sum_d softmax(logits(u))_d * C_d(u),   d in W, E, N, S, C.
///
/// Windows, for kernel size K >= 1, as offsets (di, dj) on the cell indices (cx, cy),
/// exactly as the paper's Omega(K) sets with (di, dj) read as (x index, y index):
///   W: (0, -i)   E: (0, +i)   N: (-i, 0)   S: (+i, 0)     for i = 0 .. K
///   (K + 1 cells each, the centre cell included: Omega_W(K) = {(0, i) | i in [-K, 0]});
///   C: the square |di|, |dj| <= K / 2 (integer division; 7 x 7 for K = 7).
/// These are the windows of the network's differentiable SMA (pcl_smac::net::smaWindows
/// in net/sma_torch.h), so the attention logits it learned mean the same directions here.
/// Empty cells do not count (the occupancy O in eq. 4), so every window holds at least the
/// centre cell. The network's differentiable SMA (pcl_smac::net) uses smaWindows() so that
/// training and inference see the same neighbourhoods. See docs/clustering.md.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "pcl_smac/core/bev/bev_grid.h"

namespace pcl_smac {

/// Order of the five SMA directions, in logits and centres (as SemanticBackend::smaAttentionLogits).
enum SmaDirection : int { kSmaWest = 0, kSmaEast = 1, kSmaNorth = 2, kSmaSouth = 3, kSmaCentre = 4 };
constexpr int kSmaDirections = 5;

/// Parameters of SMA. Default from the paper: K = 7.
struct SmaParams {
  int kernel_size = 7;  ///< K >= 1.
};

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
