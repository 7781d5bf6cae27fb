#include "pcl_smac/net/training_step.h"

#include <map>

namespace pcl_smac::net {

std::vector<SmaLossInput> smaOnThings(SmacNet& net, const NetOutput& out, const Batch& batch,
                                      const SmaParams& sma) {
  const int64_t B = batch.instance.size(0);
  const int64_t HW = batch.instance.size(1) * batch.instance.size(2);
  const auto inst_flat = batch.instance.reshape({-1});
  const auto idx = (inst_flat > 0).nonzero().squeeze(1);
  std::vector<SmaLossInput> result(static_cast<std::size_t>(B));
  if (idx.numel() == 0) {
    for (auto& r : result) {
      r.positions = out.offsets.sum().mul(0.0).reshape({1, 1}).expand({0, 2});
      r.instance = torch::zeros({0}, torch::kLong);
      r.centroids = torch::zeros({0, 2}, out.offsets.options());
    }
    return result;
  }
  const auto xy = batch.geometry.permute({0, 2, 3, 1}).reshape({-1, 5}).index_select(0, idx).narrow(1, 0, 2);
  const auto off = out.offsets.permute({0, 2, 3, 1}).reshape({-1, 2}).index_select(0, idx);
  const int64_t F = out.features.size(1);
  const auto feat = out.features.permute({0, 2, 3, 1}).reshape({-1, F}).index_select(0, idx);
  const auto positions = xy + off;
  std::vector<int32_t> batch_of(static_cast<std::size_t>(idx.numel()));
  const auto* ip = idx.data_ptr<int64_t>();
  for (std::size_t i = 0; i < batch_of.size(); ++i) batch_of[i] = static_cast<int32_t>(ip[i] / HW);
  const BevCells cells = buildBevCells(positions, batch_of, sma);
  const auto cell_pos = cellMean(positions, cells);
  const auto cell_feat = cellMean(feat, cells);
  const auto attended = attendedPositions(centresOfMass(cell_pos, cells), net->smaLogits(cell_feat));
  // Majority instance of each cell (ties: the smaller instance index).
  std::vector<std::map<int64_t, int>> votes(static_cast<std::size_t>(cells.count));
  const auto inst_sel = inst_flat.index_select(0, idx);
  const auto* is = inst_sel.data_ptr<int64_t>();
  for (std::size_t i = 0; i < batch_of.size(); ++i) ++votes[cells.point_cell[i]][is[i]];
  std::vector<std::vector<int64_t>> cells_of(static_cast<std::size_t>(B)), inst_of(static_cast<std::size_t>(B));
  for (int64_t c = 0; c < cells.count; ++c) {
    int64_t best = 0;
    int best_n = -1;
    for (const auto& [k, v] : votes[c])
      if (v > best_n) best = k, best_n = v;
    cells_of[cells.cell_batch[c]].push_back(c);
    inst_of[cells.cell_batch[c]].push_back(best - 1);
  }
  for (int64_t b = 0; b < B; ++b) {
    auto& r = result[b];
    const auto sel = torch::tensor(cells_of[b], torch::kLong);
    r.positions = attended.index_select(0, sel);
    r.instance = torch::tensor(inst_of[b], torch::kLong);
    r.centroids = batch.centroids[b];
  }
  return result;
}

LossTerms computeLosses(SmacNet& net, const Batch& batch, const torch::Tensor& class_weights,
                        const LossWeights& w, const SmaParams& sma, const LossPhaseObserver& after) {
  const auto done = [&after](const char* phase) {
    if (after) after(phase);
  };
  const NetOutput out = net->forward(batch.input, batch.geometry);
  done("forward");
  LossTerms t;
  t.wce = weightedCrossEntropy(out.logits, batch.semantic, class_weights);
  done("wce");
  t.lovasz = lovaszSoftmax(out.logits, batch.semantic);
  done("lovasz");
  t.tv = totalVariation(out.logits, batch.semantic);
  done("tv");
  t.offset = offsetL2(out.offsets, batch.offset, batch.instance > 0);
  done("offset");
  const auto sma_in = smaOnThings(net, out, batch, sma);
  done("sma");
  std::vector<torch::Tensor> repel, attract;
  for (const auto& s : sma_in) {
    if (s.instance.numel() == 0) continue;
    repel.push_back(repelLoss(s));
    attract.push_back(attractLoss(s));
  }
  const auto zero = out.offsets.sum() * 0.0;
  t.repel = repel.empty() ? zero : torch::stack(repel).mean();
  t.attract = attract.empty() ? zero : torch::stack(attract).mean();
  t.total = w.wce * t.wce + w.lovasz * t.lovasz + w.tv * t.tv + w.offset * t.offset + w.repel * t.repel +
            w.attract * t.attract;
  done("repel_attract");
  return t;
}

}  // namespace pcl_smac::net
