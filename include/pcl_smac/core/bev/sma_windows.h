#pragma once
/// \file sma_windows.h
/// The one specification of Sparse Multi-directional Attention's neighbourhoods (paper
/// eq. 4, the sets Omega(K)), shared by the inference SMA on the sparse BevGrid (sma.h) and
/// the network's differentiable SMA (net/sma_torch.h): SMA's parameters, its five
/// directions and their order, and the window of each direction for a kernel size K.
///
/// Offsets (dx, dy) are on the integer cell indices (cx, cy) = (floor(x / cell_size),
/// floor(y / cell_size)), with (dx, dy) read as (x index, y index):
///   W: (0, -i)   E: (0, +i)   N: (-i, 0)   S: (+i, 0)     for i = 0 .. K
///   (K + 1 cells each, the centre cell included: Omega_W(K) = {(0, i) | i in [-K, 0]});
///   C: the square |dx|, |dy| <= K / 2 (integer division; 7 x 7 for K = 7).
/// Every window is an axis-aligned box of offsets that holds the cell itself. Empty cells
/// do not count (the occupancy O in eq. 4). See docs/clustering.md.

#include <vector>

namespace pcl_smac {

/// Order of the five SMA directions, in the attention logits and the centres of mass
/// (as SemanticBackend::smaAttentionLogits and the network's SMA head).
enum SmaDirection : int { kSmaWest = 0, kSmaEast = 1, kSmaNorth = 2, kSmaSouth = 3, kSmaCentre = 4 };
constexpr int kSmaDirections = 5;

/// Parameters of SMA, as a model is trained with them and inference runs them (paper:
/// 0.5 m cells, K = 7).
struct SmaParams {
  int kernel_size = 7;     ///< K >= 1, in cells.
  double cell_size = 0.5;  ///< Side of a BEV cell, metres (> 0).
};

/// The window of one direction as a box of offsets, bounds included.
struct SmaWindowBox {
  int dx_min = 0, dx_max = 0, dy_min = 0, dy_max = 0;
  bool oneColumn() const { return dx_min == 0 && dx_max == 0; }  ///< W, E: cells (cx, cy + dy).
  bool oneRow() const { return dy_min == 0 && dy_max == 0; }     ///< N, S: cells (cx + dx, cy).
};

/// One offset of a window.
struct SmaOffset {
  int dx = 0, dy = 0;
  bool operator==(const SmaOffset& o) const { return dx == o.dx && dy == o.dy; }
};

/// Throws pcl_smac::Error unless 1 <= kernel_size.
void checkSmaKernel(int kernel_size);

/// The window of `direction` for kernel size K. Throws pcl_smac::Error for a bad K or
/// direction.
SmaWindowBox smaWindowBox(int direction, int kernel_size);

/// The offsets of the window of `direction`: for W, E, N, S from the cell outward
/// (i = 0 .. K), for C by dx, then dy, ascending. Throws as smaWindowBox.
std::vector<SmaOffset> smaWindowOffsets(int direction, int kernel_size);

}  // namespace pcl_smac
