#include "pcl_smac/net/sma_torch.h"

#include <cmath>
#include <unordered_map>

#include "pcl_smac/core/error.h"

namespace pcl_smac::net {
namespace {
// One 64-bit key per (batch, ix, iy); indices are offset to be non-negative.
constexpr int64_t kBias = 1 << 20;
inline int64_t cellKey(int64_t b, int64_t ix, int64_t iy) {
  return (b << 42) | ((ix + kBias) << 21) | (iy + kBias);
}
}  // namespace

BevCells buildBevCells(const torch::Tensor& positions, const std::vector<int32_t>& batch,
                       const SmaParams& params) {
  if (!(params.cell_size > 0)) throw Error("SMA cell size must be positive");
  const auto pos = positions.detach().to(torch::kDouble).contiguous();  // float32 is exact in double
  const int64_t m = pos.size(0);
  if (static_cast<int64_t>(batch.size()) != m) throw Error("buildBevCells: batch index size mismatch");
  const double* p = pos.data_ptr<double>();
  BevCells cells;
  cells.point_cell.resize(m);
  std::unordered_map<int64_t, int64_t> index;
  index.reserve(static_cast<std::size_t>(m));
  const double inv = 1.0 / params.cell_size;
  const auto clampIndex = [](double v) {
    return static_cast<int32_t>(std::max<double>(-kBias + 1, std::min<double>(kBias - 1, v)));
  };
  for (int64_t i = 0; i < m; ++i) {
    const double fx = std::isfinite(p[2 * i]) ? p[2 * i] : 0.0;
    const double fy = std::isfinite(p[2 * i + 1]) ? p[2 * i + 1] : 0.0;
    const int32_t ix = clampIndex(std::floor(fx * inv));
    const int32_t iy = clampIndex(std::floor(fy * inv));
    const int64_t key = cellKey(batch[i], ix, iy);
    auto it = index.find(key);
    if (it == index.end()) {
      it = index.emplace(key, cells.count++).first;
      cells.cell_batch.push_back(batch[i]);
      cells.cell_ix.push_back(ix);
      cells.cell_iy.push_back(iy);
    }
    cells.point_cell[i] = it->second;
  }
  std::vector<std::vector<SmaOffset>> windows;
  for (int d = 0; d < kSmaDirections; ++d) windows.push_back(smaWindowOffsets(d, params.kernel_size));
  std::size_t L = 0;
  for (const auto& w : windows) L = std::max(L, w.size());
  const int64_t n = cells.count;
  cells.neighbours = torch::full({n, kSmaDirections, static_cast<int64_t>(L)}, n, torch::kLong);
  cells.neighbour_mask = torch::zeros({n, kSmaDirections, static_cast<int64_t>(L)}, torch::kFloat);
  auto* nb = cells.neighbours.data_ptr<int64_t>();
  auto* mk = cells.neighbour_mask.data_ptr<float>();
  for (int64_t c = 0; c < n; ++c)
    for (int d = 0; d < kSmaDirections; ++d) {
      std::size_t slot = 0;
      for (const auto& o : windows[d]) {
        const auto it = index.find(cellKey(cells.cell_batch[c], cells.cell_ix[c] + o.dx,
                                           cells.cell_iy[c] + o.dy));
        if (it == index.end()) continue;
        const std::size_t at = (static_cast<std::size_t>(c) * kSmaDirections + d) * L + slot++;
        nb[at] = it->second;
        mk[at] = 1.0f;
      }
    }
  return cells;
}

torch::Tensor cellMean(const torch::Tensor& values, const BevCells& cells) {
  const auto idx = torch::from_blob(const_cast<int64_t*>(cells.point_cell.data()),
                                    {static_cast<int64_t>(cells.point_cell.size())}, torch::kLong)
                       .clone();
  auto sum = torch::zeros({cells.count, values.size(1)}, values.options()).index_add(0, idx, values);
  auto count = torch::zeros({cells.count}, values.options())
                   .index_add(0, idx, torch::ones({values.size(0)}, values.options()));
  return sum / count.clamp_min(1.0).unsqueeze(1);
}

torch::Tensor centresOfMass(const torch::Tensor& cell_positions, const BevCells& cells) {
  const int64_t n = cells.count;
  const auto padded = torch::cat({cell_positions, torch::zeros({1, 2}, cell_positions.options())}, 0);
  const auto gathered = padded.index_select(0, cells.neighbours.reshape({-1}))
                            .reshape({n, kSmaDirections, cells.neighbours.size(2), 2});
  const auto mask = cells.neighbour_mask.to(cell_positions.dtype()).unsqueeze(3);
  return (gathered * mask).sum(2) / mask.sum(2).clamp_min(1.0);
}

torch::Tensor attendedPositions(const torch::Tensor& centres, const torch::Tensor& logits) {
  const auto pi = torch::softmax(logits, 1).unsqueeze(2);  // n x kSmaDirections x 1
  return (centres * pi).sum(1);
}

}  // namespace pcl_smac::net
