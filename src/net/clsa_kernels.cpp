// The fused inference kernel of the CLSA convolution (see clsa_kernels.h).
#include "clsa_kernels.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <ATen/Parallel.h>

#include "pcl_smac/core/error.h"

namespace pcl_smac::net::detail {
namespace {
constexpr auto kCL = at::MemoryFormat::ChannelsLast;

void requireFloatCpu4d(const torch::Tensor& t, const char* what) {
  if (t.dim() != 4 || t.scalar_type() != torch::kFloat || !t.device().is_cpu())
    throw Error(std::string("CLSA kernel: ") + what + " must be a 4-d float CPU tensor");
}

/// One MLP layer over an image row in [channel][w] layout: result[o] = bias[o] +
/// sum_k weight[o][k] * in[k], optionally ReLU; every inner loop runs over the W columns.
void rowLayer(const float* in, int64_t in_ch, const float* weight, const float* bias, int64_t out_ch, int64_t W,
              float* result, bool relu) {
  for (int64_t o = 0; o < out_ch; ++o) {
    float* __restrict__ r = result + o * W;
    for (int64_t w = 0; w < W; ++w) r[w] = bias[o];
    for (int64_t k = 0; k < in_ch; ++k) {
      const float a = weight[o * in_ch + k];
      const float* __restrict__ v = in + k * W;
      for (int64_t w = 0; w < W; ++w) r[w] += a * v[w];
    }
    if (relu)
      for (int64_t w = 0; w < W; ++w) r[w] = std::max(r[w], 0.0f);
  }
}
/// exp(x) for x <= 0 (the softmax's shifted logits), to 2.4e-7 relative error (measured
/// over [-87, 0]), in branch-free arithmetic that the compiler vectorises (std::exp is a
/// call per element): exp(x) = 2^n e^r, n = round(x log2 e) by the 1.5 * 2^23 rounding
/// trick (whose bits also hold n as an integer), r = x - n ln 2 in two parts (Cody-Waite),
/// e^r by its degree-6 Taylor polynomial, 2^n by writing the exponent bits.
inline float expNonPositive(float x) {
  x = std::max(x, -87.0f);  // keeps 2^n a normal float
  const float shifted = x * 1.44269504088896341f + 12582912.0f;
  const float n = shifted - 12582912.0f;
  const std::int32_t n_int = __builtin_bit_cast(std::int32_t, shifted) - 0x4B400000;
  const float r = (x - n * 0.693145751953125f) - n * 1.428606765330187e-06f;
  const float p = 1.0f + r * (1.0f + r * (0.5f + r * (1.0f / 6 + r * (1.0f / 24 + r * (1.0f / 120 + r * (1.0f / 720))))));
  return p * __builtin_bit_cast(float, (n_int + 127) << 23);
}
}  // namespace

torch::Tensor clsaAttendFused(const torch::Tensor& x_in, const torch::Tensor& geometry_in, const ClsaMlpWeights& mlp,
                              const std::vector<std::pair<int, int>>& offsets, float clamp_metres) {
  requireFloatCpu4d(x_in, "features");
  requireFloatCpu4d(geometry_in, "geometry");
  const auto x = x_in.contiguous();             // NCHW: a channel's row is contiguous along w
  const auto g = geometry_in.contiguous(kCL);   // a pixel's 5 geometry values are contiguous
  const int64_t B = x.size(0), C = x.size(1), H = x.size(2), W = x.size(3);
  const int64_t N = static_cast<int64_t>(offsets.size());
  if (g.size(0) != B || g.size(1) != 5 || g.size(2) != H || g.size(3) != W)
    throw Error("CLSA kernel: geometry must be B x 5 x H x W of the features");
  const auto w0 = mlp.w0.contiguous(), b0 = mlp.b0.contiguous(), w1 = mlp.w1.contiguous(), b1 = mlp.b1.contiguous(),
             w2 = mlp.w2.contiguous(), b2 = mlp.b2.contiguous();
  const int64_t K = w0.size(0);  // hidden width
  if (N == 0 || w0.size(1) != 5 || w1.size(0) != K || w1.size(1) != K || w2.size(0) != C || w2.size(1) != K ||
      b0.numel() != K || b1.numel() != K || b2.numel() != C)
    throw Error("CLSA kernel: MLP weights do not match 5 -> hidden -> hidden -> channels");
  auto out = torch::empty({B, C, H, W}, x.options());
  const float* xs = x.data_ptr<float>();
  const float* gs = g.data_ptr<float>();
  float* os = out.data_ptr<float>();
  const float *W0 = w0.data_ptr<float>(), *B0 = b0.data_ptr<float>(), *W1 = w1.data_ptr<float>(),
              *B1 = b1.data_ptr<float>(), *W2 = w2.data_ptr<float>(), *B2 = b2.data_ptr<float>();
  // Row buffers, structure of arrays ([channel][w]) so that every inner loop runs over w.
  at::parallel_for(0, B * H, 1, [&](int64_t begin, int64_t end) {
    std::vector<float> geo(5 * W), h1(K * W), h2(K * W), logits(N * C * W), m(C * W), den(C * W), e(W);
    for (int64_t row = begin; row < end; ++row) {
      const int64_t b = row / H, h = row % H;
      const float* centre = gs + (b * H + h) * W * 5;  // channels-last row of the geometry
      for (int64_t i = 0; i < N; ++i) {
        const int64_t nh = h + offsets[i].first, dj = offsets[i].second;
        for (int64_t w = 0; w < W; ++w) {
          const int64_t nw = w + dj;
          const float* c = centre + w * 5;
          if (nh < 0 || nh >= H || nw < 0 || nw >= W) {
            for (int k = 0; k < 5; ++k) geo[k * W + w] = 0.0f;
            continue;
          }
          // The same relative geometry as relativeGeometry() in blocks.cpp (test_blocks checks).
          const float* n = gs + ((b * H + nh) * W + nw) * 5;
          const float both = c[4] * n[4];
          for (int k = 0; k < 4; ++k) geo[k * W + w] = std::clamp((n[k] - c[k]) * both, -clamp_metres, clamp_metres);
          geo[4 * W + w] = n[4];
        }
        rowLayer(geo.data(), 5, W0, B0, K, W, h1.data(), true);
        rowLayer(h1.data(), K, W1, B1, K, W, h2.data(), true);
        rowLayer(h2.data(), K, W2, B2, C, W, logits.data() + i * C * W, false);
      }
      // Softmax over the neighbours per (channel, w), then the attended sum of the features.
      float* __restrict__ mx = m.data();
      float* __restrict__ dn = den.data();
      float* __restrict__ ex = e.data();
      const float* __restrict__ lg = logits.data();
      for (int64_t k = 0; k < C * W; ++k) mx[k] = lg[k];
      for (int64_t i = 1; i < N; ++i)
        for (int64_t k = 0; k < C * W; ++k) mx[k] = std::max(mx[k], lg[i * C * W + k]);
      for (int64_t k = 0; k < C * W; ++k) dn[k] = 0.0f;
      float* out_row = os + b * C * H * W + h * W;  // + c * H * W: channel c of this row
      for (int64_t c = 0; c < C; ++c)
        for (int64_t w = 0; w < W; ++w) out_row[c * H * W + w] = 0.0f;
      for (int64_t i = 0; i < N; ++i) {
        const int64_t nh = h + offsets[i].first, dj = offsets[i].second;
        const bool row_inside = nh >= 0 && nh < H;
        const int64_t w0i = std::max<int64_t>(0, -dj), w1i = std::min<int64_t>(W, W - dj);
        for (int64_t c = 0; c < C; ++c) {
          const float* __restrict__ li = lg + (i * C + c) * W;
          const float* __restrict__ mc = mx + c * W;
          float* __restrict__ dc = dn + c * W;
          for (int64_t w = 0; w < W; ++w) ex[w] = expNonPositive(li[w] - mc[w]);
          for (int64_t w = 0; w < W; ++w) dc[w] += ex[w];
          if (!row_inside || w1i <= w0i) continue;  // neighbours in the padding are zero
          const float* __restrict__ xi = xs + ((b * C + c) * H + nh) * W + dj;
          float* __restrict__ num = out_row + c * H * W;
          for (int64_t w = w0i; w < w1i; ++w) num[w] += ex[w] * xi[w];
        }
      }
      for (int64_t c = 0; c < C; ++c) {
        float* __restrict__ num = out_row + c * H * W;
        const float* __restrict__ dc = dn + c * W;
        for (int64_t w = 0; w < W; ++w) num[w] /= dc[w];
      }
    }
  });
  return out;
}

}  // namespace pcl_smac::net::detail
