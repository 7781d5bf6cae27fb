#include "pcl_smac/core/range/knn.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "pcl_smac/core/error.h"
#include "pcl_smac/core/pipeline/threads.h"

namespace pcl_smac {
namespace {

// Inverse Gaussian weights 1 - G of an S x S window, G normalised to sum 1 (as RangeNet++'s
// kernel).
std::vector<float> inverseGaussian(int S, float sigma) {
  std::vector<float> inv_gauss(static_cast<std::size_t>(S) * S);
  const double mean = (S - 1) / 2.0, var = static_cast<double>(sigma) * sigma;
  double sum = 0.0;
  std::vector<double> g(inv_gauss.size());
  for (int a = 0; a < S; ++a)
    for (int b = 0; b < S; ++b) {
      g[a * S + b] = (1.0 / (2.0 * M_PI * var)) *
                     std::exp(-((a - mean) * (a - mean) + (b - mean) * (b - mean)) / (2.0 * var));
      sum += g[a * S + b];
    }
  for (std::size_t k = 0; k < g.size(); ++k) inv_gauss[k] = static_cast<float>(1.0 - g[k] / sum);
  return inv_gauss;
}

void checkKnnInput(const RangeImage& image, const Cloud& cloud, const std::vector<int>& pixel_labels,
                   int num_classes, const KnnParams& params) {
  if (pixel_labels.size() != image.pixelCount()) throw Error("knnLabelTransfer: label image size mismatch");
  if (cloud.size() != image.point_pixel.size()) throw Error("knnLabelTransfer: cloud does not match the image");
  if (params.window < 1 || params.window % 2 == 0) throw Error("knnLabelTransfer: window must be odd");
  if (params.k < 1 || params.k > params.window * params.window) throw Error("knnLabelTransfer: bad k");
  if (num_classes < 2) throw Error("knnLabelTransfer: need at least 2 classes");
}

// The loops run on OpenMP threads, the runtime LibTorch's CPU kernels use: the vote starts
// right after the network, whose worker threads are still spinning in their barrier and take
// the work at once (TBB workers had to wake while those threads held the cores).
int threadCount(int threads) { return threads > 0 ? threads : availableCores(); }

// Per pixel of the H x W image: 1 when every non-empty pixel of its S x S window in the
// padded arrays (empty pixels have infinite range and never vote; the padding has range 0
// and label 0) carries the pixel's own label. The vote of any point there returns that
// label whatever the ranges, so the window's distances need not be computed. Min and max
// filters over the window, a pass along the rows and one along the columns.
std::vector<std::uint8_t> labelUniformWindows(const std::vector<float>& range, const std::vector<int>& label,
                                              int H, int W, int S, int threads) {
  const std::size_t Wp = static_cast<std::size_t>(W) + S - 1, Hp = static_cast<std::size_t>(H) + S - 1;
  constexpr int kNone = std::numeric_limits<int>::max();
  std::vector<int> row_lo(Hp * W), row_hi(Hp * W);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::size_t r = 0; r < Hp; ++r) {
    const float* rr = &range[r * Wp];
    const int* ll = &label[r * Wp];
    for (int c = 0; c < W; ++c) {
      int lo = kNone, hi = -kNone;
      for (int b = 0; b < S; ++b) {
        const bool empty = rr[c + b] == std::numeric_limits<float>::infinity();
        lo = std::min(lo, empty ? kNone : ll[c + b]);
        hi = std::max(hi, empty ? -kNone : ll[c + b]);
      }
      row_lo[r * W + c] = lo;
      row_hi[r * W + c] = hi;
    }
  }
  std::vector<std::uint8_t> settled(static_cast<std::size_t>(H) * W);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int r = 0; r < H; ++r) {
    for (int c = 0; c < W; ++c) {
      int lo = kNone, hi = -kNone;
      for (int a = 0; a < S; ++a) {
        lo = std::min(lo, row_lo[(r + a) * static_cast<std::size_t>(W) + c]);
        hi = std::max(hi, row_hi[(r + a) * static_cast<std::size_t>(W) + c]);
      }
      const int own = label[(r + S / 2) * Wp + c + S / 2];
      settled[static_cast<std::size_t>(r) * W + c] = lo == hi && lo == own;
    }
  }
  return settled;
}

}  // namespace


std::vector<int> pixelLookupLabels(const RangeImage& image, const std::vector<int>& pixel_labels) {
  if (pixel_labels.size() != image.pixelCount()) throw Error("pixelLookupLabels: label image size mismatch");
  std::vector<int> out(image.point_pixel.size(), 0);
  for (std::size_t i = 0; i < out.size(); ++i)
    if (image.point_pixel[i] >= 0) out[i] = pixel_labels[image.point_pixel[i]];
  return out;
}

std::vector<int> knnLabelTransfer(const RangeImage& image, const Cloud& cloud,
                                  const std::vector<int>& pixel_labels, int num_classes,
                                  const KnnParams& params, int threads) {
  if (params.reference) return knnLabelTransferReference(image, cloud, pixel_labels, num_classes, params);
  checkKnnInput(image, cloud, pixel_labels, num_classes, params);
  const int S = params.window, half = S / 2, K = params.k, C = num_classes;
  const std::vector<float> inv_gauss = inverseGaussian(S, params.sigma);
  const float inf = std::numeric_limits<float>::infinity();
  const float cutoff = params.cutoff;
  const int H = image.height, W = image.width, T = threadCount(threads);
  // The ranges (empty pixels at infinity) and labels with a border of `half` pixels of the
  // reference's zero padding (range 0, label 0), so that every window is read without a
  // bounds test, row by row.
  const std::size_t Wp = static_cast<std::size_t>(W) + 2 * half, Hp = static_cast<std::size_t>(H) + 2 * half;
  std::vector<float> range(Hp * Wp, 0.0f);
  std::vector<int> label(Hp * Wp, 0);
  for (int r = 0; r < H; ++r) {
    const std::size_t src = static_cast<std::size_t>(r) * W, dst = (r + half) * Wp + half;
    for (int c = 0; c < W; ++c) {
      const float v = image.range[src + c];
      range[dst + c] = v < 0.0f ? inf : v;
      label[dst + c] = pixel_labels[src + c];
    }
  }
  std::vector<std::uint8_t> settled;
  std::vector<int> out(cloud.size(), 0);
  // The window size as a compile-time constant for the common sizes (SalsaNext 5, CENet 7),
  // so that the per-point loops over it unroll; any other odd size runs the same code.
  const auto vote = [&](auto fixed_size) {
    constexpr int kFixed = decltype(fixed_size)::value;
    const int S = kFixed > 0 ? kFixed : params.window;
    const std::ptrdiff_t points = static_cast<std::ptrdiff_t>(cloud.size());
#pragma omp parallel num_threads(T)
    {
      std::vector<float> d(static_cast<std::size_t>(S) * S), best_d(K);
      std::vector<int> lab(d.size()), best_l(K);
      std::vector<std::pair<float, int>> cand;  // the reference's selection, for ties only
#pragma omp for schedule(dynamic, 4096)
      for (std::ptrdiff_t i = 0; i < points; ++i) {
        const std::int32_t pix = image.point_pixel[i];
        if (pix < 0) continue;
        if (settled[pix]) {  // every pixel that can vote carries the pixel's own label
          out[i] = pixel_labels[pix];
          continue;
        }
        const std::size_t row = static_cast<std::size_t>(pix / W), col = static_cast<std::size_t>(pix % W);
        const auto& p = cloud[i];
        const float r_p = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
        // The window: padded (row, col) is the top-left corner of the original's window.
        for (int a = 0; a < S; ++a) {
          const float* rr = &range[(row + a) * Wp + col];
          const int* ll = &label[(row + a) * Wp + col];
          const float* g = &inv_gauss[static_cast<std::size_t>(a) * S];
          for (int b = 0; b < S; ++b) {
            const float v = std::fabs(rr[b] - r_p) * g[b];
            d[a * S + b] = v != v ? inf : v;
            lab[a * S + b] = ll[b];
          }
        }
        const int centre = half * S + half;
        d[centre] = 0.0f;  // the centre holds the point's own range: |r_p - r_p| (1 - G) = 0
        const int own = pixel_labels[pix];
        lab[centre] = own;
        // Only the neighbours within the cutoff can vote. When they all carry the point's
        // own label (most points, inside a region), that label is the outcome whichever k
        // are nearest; when at most k are within it, they are all among the k nearest.
        int within = 0, mismatched = 0;  // counts, without branches, so that the loop vectorises
        for (int k = 0; k < S * S; ++k) {
          const int in = d[k] <= cutoff;
          within += in;
          mismatched += in & (lab[k] != own);
        }
        if (mismatched == 0) {
          out[i] = own;
          continue;
        }
        // More than K within the cutoff, of which fewer than half of K carry another label:
        // whichever K are nearest, more than half of them vote for the pixel's own class
        // (if it votes at all), so the selection need not be made.
        if (within > K && own >= 1 && own < C && 2 * mismatched < K) {
          out[i] = own;
          continue;
        }
        int n = 0;
        if (within <= K) {
          for (int k = 0; k < S * S; ++k)
            if (d[k] <= cutoff) {
              best_d[n] = d[k];
              best_l[n++] = lab[k];
            }
        } else {
          // The K smallest distances, sorted (insertion; strict <, so the first of equal
          // distances stays). More than K lie within the cutoff, so the K nearest are among
          // them: the others are not candidates.
          for (int k = 0; k < S * S; ++k) {
            const float v = d[k];
            if (!(v <= cutoff) || (n == K && !(v < best_d[K - 1]))) continue;
            int j = n < K ? n++ : K - 1;
            for (; j > 0 && v < best_d[j - 1]; --j) {
              best_d[j] = best_d[j - 1];
              best_l[j] = best_l[j - 1];
            }
            best_d[j] = v;
            best_l[j] = lab[k];
          }
          // The K-th distance is within the cutoff here; tied with one left out, which of
          // them votes is the reference's choice.
          const float t = best_d[K - 1];
          int tied_all = 0, tied_best = 0;
          for (int k = 0; k < S * S; ++k) tied_all += d[k] == t;
          for (int k = 0; k < K; ++k) tied_best += best_d[k] == t;
          if (tied_all > tied_best) {
            cand.resize(d.size());
            for (std::size_t k = 0; k < d.size(); ++k) cand[k] = {d[k], lab[k]};
            std::partial_sort(cand.begin(), cand.begin() + K, cand.end(),
                              [](const auto& x, const auto& y) { return x.first < y.first; });
            for (int k = 0; k < K; ++k) {
              best_d[k] = cand[k].first;
              best_l[k] = cand[k].second;
            }
          }
        }
        // The vote: most neighbours within the cutoff, the smallest class among equals.
        int best = 0, best_votes = 0;
        for (int a = 0; a < n; ++a) {
          const int l = best_l[a];
          if (best_d[a] > cutoff || l < 1 || l >= C) continue;
          int votes = 0;
          for (int b = 0; b < n; ++b) votes += best_l[b] == l && best_d[b] <= cutoff;
          if (votes > best_votes || (votes == best_votes && l < best)) {
            best = l;
            best_votes = votes;
          }
        }
        out[i] = best_votes > 0 ? best : own;
      }
    }
  };
  settled = labelUniformWindows(range, label, H, W, S, T);
  if (params.window == 5)
    vote(std::integral_constant<int, 5>());
  else if (params.window == 7)
    vote(std::integral_constant<int, 7>());
  else
    vote(std::integral_constant<int, 0>());
  return out;
}

std::vector<int> knnLabelTransferReference(const RangeImage& image, const Cloud& cloud,
                                           const std::vector<int>& pixel_labels, int num_classes,
                                           const KnnParams& params) {
  checkKnnInput(image, cloud, pixel_labels, num_classes, params);
  const int S = params.window, half = S / 2;
  const std::vector<float> inv_gauss = inverseGaussian(S, params.sigma);
  const float inf = std::numeric_limits<float>::infinity();
  const int H = image.height, W = image.width, C = num_classes;
  std::vector<int> out(cloud.size(), 0);
  // Points are independent: split them over every core, each thread with its own scratch space.
  const std::ptrdiff_t points = static_cast<std::ptrdiff_t>(cloud.size());
#pragma omp parallel num_threads(threadCount(0))
  {
    std::vector<std::pair<float, int>> cand(S * S);
    std::vector<int> votes(C + 1);
#pragma omp for schedule(dynamic, 4096)
    for (std::ptrdiff_t i = 0; i < points; ++i) {
      const std::int32_t pix = image.point_pixel[i];
      if (pix < 0) continue;
      const int row = pix / W, col = pix % W;
      const auto& p = cloud[i];
      const float r_p = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
      for (int a = 0; a < S; ++a)
        for (int b = 0; b < S; ++b) {
          const int k = a * S + b;
          const int rr = row + a - half, cc = col + b - half;
          float r_k;
          int label;
          if (rr < 0 || rr >= H || cc < 0 || cc >= W) {
            r_k = 0.0f;  // zero padding, as the reference's unfold; its label is 0
            label = 0;
          } else {
            const std::size_t q = static_cast<std::size_t>(rr) * W + cc;
            r_k = image.range[q] < 0.0f ? inf : image.range[q];
            label = pixel_labels[q];
          }
          if (a == half && b == half) r_k = r_p;
          float d = std::fabs(r_k - r_p) * inv_gauss[k];
          if (std::isnan(d)) d = inf;
          cand[k] = {d, label};
        }
      std::partial_sort(cand.begin(), cand.begin() + params.k, cand.end(),
                        [](const auto& x, const auto& y) { return x.first < y.first; });
      std::fill(votes.begin(), votes.end(), 0);
      for (int k = 0; k < params.k; ++k) {
        if (cand[k].first > params.cutoff) continue;
        const int l = cand[k].second;
        if (l >= 1 && l < C) ++votes[l];
      }
      int best = 0, best_votes = 0;
      for (int l = 1; l < C; ++l)
        if (votes[l] > best_votes) {
          best = l;
          best_votes = votes[l];
        }
      out[i] = best_votes > 0 ? best : pixel_labels[pix];
    }
  }
  return out;
}

}  // namespace pcl_smac
