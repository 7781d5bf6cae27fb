#include "pcl_smac/net/losses.h"

#include <algorithm>
#include <cmath>

#include "pcl_smac/core/error.h"

namespace pcl_smac::net {
namespace {
// Euclidean norm with a smooth floor, so that coinciding points have a finite gradient.
torch::Tensor safeNorm(const torch::Tensor& v, int64_t dim) {
  return torch::sqrt(v.square().sum(dim) + 1e-8);
}
torch::Tensor zeroLike(const torch::Tensor& t) { return (t.sum() * 0.0); }
}  // namespace

std::vector<float> classWeightsFromFrequencies(const std::vector<double>& frequencies,
                                               const std::vector<int>& ignored, double eps, double power) {
  if (!(power > 0.0 && power <= 4.0)) throw Error("class weights: power must be in (0, 4]");
  std::vector<float> w(frequencies.size(), 0.0f);
  double sum = 0.0;
  int n = 0;
  for (std::size_t c = 0; c < w.size(); ++c) {
    if (std::find(ignored.begin(), ignored.end(), static_cast<int>(c)) != ignored.end()) continue;
    w[c] = static_cast<float>(std::pow(std::max(0.0, frequencies[c]) + eps, -power));
    sum += w[c];
    ++n;
  }
  if (n == 0 || sum <= 0) throw Error("class weights: every class is ignored");
  for (auto& x : w) x = static_cast<float>(x * n / sum);
  return w;
}

torch::Tensor weightedCrossEntropy(const torch::Tensor& logits, const torch::Tensor& labels,
                                   const torch::Tensor& class_weights) {
  if ((labels > 0).sum().item<int64_t>() == 0) return zeroLike(logits);
  namespace F = torch::nn::functional;
  return F::cross_entropy(logits, labels,
                          F::CrossEntropyFuncOptions().weight(class_weights).ignore_index(0));
}

torch::Tensor lovaszGrad(const torch::Tensor& gt_sorted) {
  const auto gts = gt_sorted.sum();
  const auto intersection = gts - gt_sorted.cumsum(0);
  const auto uni = gts + (1.0 - gt_sorted).cumsum(0);
  auto jaccard = 1.0 - intersection / uni;
  const int64_t p = gt_sorted.size(0);
  if (p > 1) {
    using torch::indexing::Slice;
    jaccard = torch::cat({jaccard.slice(0, 0, 1), jaccard.slice(0, 1, p) - jaccard.slice(0, 0, p - 1)});
  }
  return jaccard;
}

torch::Tensor lovaszSoftmax(const torch::Tensor& logits, const torch::Tensor& labels) {
  const int64_t C = logits.size(1);
  const auto probs = torch::softmax(logits, 1).permute({0, 2, 3, 1}).reshape({-1, C});
  const auto lab = labels.reshape({-1});
  const auto valid = (lab > 0).nonzero().squeeze(1);
  if (valid.numel() == 0) return zeroLike(logits);
  const auto l = lab.index_select(0, valid);
  // Classes present in the labels (1..C-1), all sorted at once (one column per class).
  const auto counts = torch::bincount(l, {}, C);
  auto present = (counts > 0).nonzero().squeeze(1);
  present = present.index({present > 0});
  if (present.numel() == 0) return zeroLike(logits);
  const auto p = probs.index_select(0, valid).index_select(1, present);      // P x Cp
  const auto fg = (l.unsqueeze(1) == present.unsqueeze(0)).to(p.dtype());  // P x Cp
  const auto errors = (fg - p).abs();
  const auto sorted = errors.sort(0, /*descending=*/true);
  const auto fg_sorted = fg.gather(0, std::get<1>(sorted));
  const auto gts = fg_sorted.sum(0, true);
  const auto intersection = gts - fg_sorted.cumsum(0);
  const auto uni = gts + (1.0 - fg_sorted).cumsum(0);
  auto jaccard = 1.0 - intersection / uni;
  const int64_t P = jaccard.size(0);
  if (P > 1) jaccard = torch::cat({jaccard.slice(0, 0, 1), jaccard.slice(0, 1, P) - jaccard.slice(0, 0, P - 1)}, 0);
  return (std::get<0>(sorted) * jaccard).sum(0).mean();
}

torch::Tensor totalVariation(const torch::Tensor& logits, const torch::Tensor& labels) {
  using torch::indexing::None;
  using torch::indexing::Slice;
  const int64_t C = logits.size(1);
  const auto valid = (labels > 0);
  const auto onehot = torch::one_hot(labels.clamp_min(0), C).permute({0, 3, 1, 2}).to(logits.dtype());
  const auto err = torch::softmax(logits, 1) - onehot;
  const auto vf = valid.to(logits.dtype());
  // Horizontal pairs (column j, j+1) and vertical pairs (row i, i+1).
  const auto dh = (err.index({Slice(), Slice(), Slice(), Slice(1, None)}) -
                   err.index({Slice(), Slice(), Slice(), Slice(None, -1)}))
                      .abs()
                      .sum(1);
  const auto mh = vf.index({Slice(), Slice(), Slice(1, None)}) * vf.index({Slice(), Slice(), Slice(None, -1)});
  const auto dv = (err.index({Slice(), Slice(), Slice(1, None), Slice()}) -
                   err.index({Slice(), Slice(), Slice(None, -1), Slice()}))
                      .abs()
                      .sum(1);
  const auto mv = vf.index({Slice(), Slice(1, None), Slice()}) * vf.index({Slice(), Slice(None, -1), Slice()});
  const auto pairs = mh.sum() + mv.sum();
  if (pairs.item<double>() == 0) return zeroLike(logits);
  return ((dh * mh).sum() + (dv * mv).sum()) / pairs;
}

torch::Tensor offsetL2(const torch::Tensor& offsets, const torch::Tensor& target, const torch::Tensor& mask) {
  const auto m = mask.to(offsets.dtype());
  const auto count = m.sum();
  if (count.item<double>() == 0) return zeroLike(offsets);
  return ((offsets - target).square().sum(1) * m).sum() / count;
}

namespace {
// Per-instance mean of a per-cell quantity, then the mean over the instances present.
torch::Tensor meanOverInstances(const torch::Tensor& per_cell, const torch::Tensor& instance, int64_t I) {
  auto sum = torch::zeros({I}, per_cell.options()).index_add(0, instance, per_cell);
  auto cnt = torch::zeros({I}, per_cell.options()).index_add(0, instance, torch::ones_like(per_cell));
  const auto present = cnt > 0;
  return (sum.index({present}) / cnt.index({present})).mean();
}
}  // namespace

torch::Tensor repelLoss(const SmaLossInput& in) {
  const int64_t n = in.positions.size(0);
  const int64_t I = in.centroids.size(0);
  if (n == 0) return zeroLike(in.positions);
  const auto present = torch::zeros({I}, torch::kLong).index_add(0, in.instance, torch::ones({n}, torch::kLong)) > 0;
  if (present.sum().item<int64_t>() < 2) return zeroLike(in.positions);
  // d_i: distance from the centroid of i to the closest other present instance's centroid.
  const auto big = 1e9;
  const auto cd = safeNorm(in.centroids.unsqueeze(1) - in.centroids.unsqueeze(0), 2);
  const auto eye = torch::eye(I, torch::kBool);
  const auto absent = (~present).unsqueeze(0).expand({I, I});
  const auto d = std::get<0>(cd.masked_fill(eye | absent, big).min(1)).detach();
  // d^_{i,p}: distance from cell p to the closest cell of another instance.
  const auto pd = safeNorm(in.positions.unsqueeze(1) - in.positions.unsqueeze(0), 2);
  const auto same = in.instance.unsqueeze(1) == in.instance.unsqueeze(0);
  const auto dhat = std::get<0>(pd.masked_fill(same, big).min(1));
  const auto hinge = torch::relu(d.index_select(0, in.instance) - dhat);
  return meanOverInstances(hinge, in.instance, I);
}

torch::Tensor attractLoss(const SmaLossInput& in) {
  const int64_t n = in.positions.size(0);
  const int64_t I = in.centroids.size(0);
  if (n == 0) return zeroLike(in.positions);
  auto sum = torch::zeros({I, 2}, in.positions.options()).index_add(0, in.instance, in.positions);
  auto cnt = torch::zeros({I}, in.positions.options())
                 .index_add(0, in.instance, torch::ones({n}, in.positions.options()));
  const auto mean = sum / cnt.clamp_min(1.0).unsqueeze(1);
  const auto dist = safeNorm(in.positions - mean.index_select(0, in.instance), 1);
  return meanOverInstances(dist, in.instance, I);
}

}  // namespace pcl_smac::net
