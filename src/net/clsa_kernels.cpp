// The fused inference kernel of the CLSA convolution (see clsa_kernels.h).
#include "clsa_kernels.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <ATen/Parallel.h>

#include "pcl_smac/core/error.h"

// The kernel's instruction-set clones: GCC's target_clones on x86-64 (clang names the
// targets otherwise). They need ifunc resolution at load time, which the sanitizers'
// run-time (itself set up at load time) does not support: no clones there.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__) && \
    !defined(__SANITIZE_THREAD__)
#define PCL_SMAC_CLSA_CLONES 1
#endif
#ifndef PCL_SMAC_CLSA_CLONES
#define PCL_SMAC_CLSA_CLONES 0
#endif

namespace pcl_smac::net::detail {
namespace {

void requireFloatCpu4d(const torch::Tensor& t, const char* what) {
  if (t.dim() != 4 || t.scalar_type() != torch::kFloat || !t.device().is_cpu())
    throw Error(std::string("CLSA kernel: ") + what + " must be a 4-d float CPU tensor");
}

// Columns per tile: the row's work runs tile by tile, so that every buffer of a tile (the
// neighbours' logits, N x C x kTile floats, the largest) stays in the core's L2 cache.
constexpr int64_t kTile = 128;

/// One MLP layer over a tile in [channel][column] layout (row stride kTile): result[o] =
/// bias[o] + sum_k weight[o][k] * in[k], optionally ReLU; the inner loops run over the
/// columns. Inlined into the tile kernel, whose instruction set it then uses.
__attribute__((always_inline)) inline void tileLayer(const float* in, int64_t in_ch, const float* weight,
                                                     const float* bias, int64_t out_ch, int64_t tw, float* result,
                                                     bool relu) {
  for (int64_t o = 0; o < out_ch; ++o) {
    float* __restrict__ r = result + o * kTile;
    for (int64_t w = 0; w < tw; ++w) r[w] = bias[o];
    for (int64_t k = 0; k < in_ch; ++k) {
      const float a = weight[o * in_ch + k];
      const float* __restrict__ v = in + k * kTile;
      for (int64_t w = 0; w < tw; ++w) r[w] += a * v[w];
    }
    if (relu)
      for (int64_t w = 0; w < tw; ++w) r[w] = std::max(r[w], 0.0f);
  }
}
/// exp(x) for x <= 0 (the softmax's shifted logits), to 2.4e-7 relative error (measured
/// over [-87, 0]), in branch-free arithmetic that the compiler vectorises (std::exp is a
/// call per element): exp(x) = 2^n e^r, n = round(x log2 e) by the 1.5 * 2^23 rounding
/// trick (whose bits also hold n as an integer), r = x - n ln 2 in two parts (Cody-Waite),
/// e^r by its degree-6 Taylor polynomial, 2^n by writing the exponent bits.
__attribute__((always_inline)) inline float expNonPositive(float x) {
  x = std::max(x, -87.0f);  // keeps 2^n a normal float
  const float shifted = x * 1.44269504088896341f + 12582912.0f;
  const float n = shifted - 12582912.0f;
  const std::int32_t n_int = __builtin_bit_cast(std::int32_t, shifted) - 0x4B400000;
  const float r = (x - n * 0.693145751953125f) - n * 1.428606765330187e-06f;
  const float p = 1.0f + r * (1.0f + r * (0.5f + r * (1.0f / 6 + r * (1.0f / 24 + r * (1.0f / 120 + r * (1.0f / 720))))));
  return p * __builtin_bit_cast(float, (n_int + 127) << 23);
}

/// Everything one kernel call shares: the tensors' data, sizes and MLP weights.
struct AttendProblem {
  const float* x;     ///< features, NCHW
  const float* g;     ///< geometry, NCHW with `pad` zero columns on either side of each row
  const float* zero;  ///< a zero row of the padded width (the neighbours above or below the image)
  float* out;         ///< NCHW
  int64_t C, H, W, K, pad;
  const float *w0, *b0, *w1, *b1, *w2, *b2;
  const std::vector<std::pair<int, int>>* offsets;
  float clamp;
};

/// Per-thread buffers of one tile.
struct TileBuffers {
  explicit TileBuffers(const AttendProblem& p)
      : geo(5 * kTile), h1(p.K * kTile), h2(p.K * kTile), logits(p.offsets->size() * p.C * kTile),
        m(p.C * kTile), den(p.C * kTile), e(kTile) {}
  std::vector<float> geo, h1, h2, logits, m, den, e;
};

/// Columns [w_begin, w_begin + tw) of image row h of scan b. Built for AVX2 + FMA as well as
/// for the baseline instruction set, the one the CPU has chosen at load time (target_clones),
/// so the library runs on any x86-64 and uses the wide units where they exist.
#if PCL_SMAC_CLSA_CLONES
__attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
void attendTile(const AttendProblem& p, int64_t b, int64_t h, int64_t w_begin, int64_t tw, TileBuffers& buf) {
  const int64_t C = p.C, H = p.H, W = p.W, K = p.K;
  const auto& offsets = *p.offsets;
  const int64_t N = static_cast<int64_t>(offsets.size());
  float* geo = buf.geo.data();
  const int64_t Wp = W + 2 * p.pad;  // padded row length of the geometry
  const auto geometryRow = [&](int64_t row, int k) {  // column w_begin of channel k, padded row `row`
    return (row < 0 || row >= H ? p.zero : p.g + ((b * 5 + k) * H + row) * Wp) + p.pad + w_begin;
  };
  const float* centre[5];
  for (int k = 0; k < 5; ++k) centre[k] = geometryRow(h, k);
  for (int64_t i = 0; i < N; ++i) {
    const int64_t nh = h + offsets[i].first, dj = offsets[i].second;
    // A neighbour outside the image reads the zero padding: its validity 0 makes every term
    // 0, as relativeGeometry() in blocks.cpp gives it (test_blocks checks the two agree).
    const float* n[5];
    for (int k = 0; k < 5; ++k) n[k] = geometryRow(nh, k) + dj;
    const float* __restrict__ cv = centre[4];
    const float* __restrict__ nv = n[4];
    for (int k = 0; k < 4; ++k) {
      const float* __restrict__ ck = centre[k];
      const float* __restrict__ nk = n[k];
      float* __restrict__ gk = geo + k * kTile;
      for (int64_t w = 0; w < tw; ++w) gk[w] = std::clamp((nk[w] - ck[w]) * (cv[w] * nv[w]), -p.clamp, p.clamp);
    }
    for (int64_t w = 0; w < tw; ++w) geo[4 * kTile + w] = nv[w];
    tileLayer(geo, 5, p.w0, p.b0, K, tw, buf.h1.data(), true);
    tileLayer(buf.h1.data(), K, p.w1, p.b1, K, tw, buf.h2.data(), true);
    tileLayer(buf.h2.data(), K, p.w2, p.b2, C, tw, buf.logits.data() + i * C * kTile, false);
  }
  // Softmax over the neighbours per (channel, column), then the attended sum of the features.
  float* __restrict__ mx = buf.m.data();
  float* __restrict__ dn = buf.den.data();
  float* __restrict__ ex = buf.e.data();
  const float* __restrict__ lg = buf.logits.data();
  const int64_t CT = C * kTile;
  for (int64_t k = 0; k < CT; ++k) mx[k] = lg[k];
  for (int64_t i = 1; i < N; ++i)
    for (int64_t k = 0; k < CT; ++k) mx[k] = std::max(mx[k], lg[i * CT + k]);
  for (int64_t k = 0; k < CT; ++k) dn[k] = 0.0f;
  float* out_tile = p.out + b * C * H * W + h * W + w_begin;  // + c * H * W: channel c
  for (int64_t c = 0; c < C; ++c)
    for (int64_t w = 0; w < tw; ++w) out_tile[c * H * W + w] = 0.0f;
  for (int64_t i = 0; i < N; ++i) {
    const int64_t nh = h + offsets[i].first, dj = offsets[i].second;
    const bool row_inside = nh >= 0 && nh < H;
    // Columns of the tile whose neighbour lies inside the image (the padding is zero).
    const int64_t wa = std::clamp<int64_t>(-dj - w_begin, 0, tw), wb = std::clamp<int64_t>(W - dj - w_begin, 0, tw);
    for (int64_t c = 0; c < C; ++c) {
      const float* __restrict__ li = lg + i * CT + c * kTile;
      const float* __restrict__ mc = mx + c * kTile;
      float* __restrict__ dc = dn + c * kTile;
      for (int64_t w = 0; w < tw; ++w) ex[w] = expNonPositive(li[w] - mc[w]);
      for (int64_t w = 0; w < tw; ++w) dc[w] += ex[w];
      if (!row_inside || wb <= wa) continue;
      const float* __restrict__ xi = p.x + ((b * C + c) * H + nh) * W + w_begin + dj;
      float* __restrict__ num = out_tile + c * H * W;
      for (int64_t w = wa; w < wb; ++w) num[w] += ex[w] * xi[w];
    }
  }
  for (int64_t c = 0; c < C; ++c) {
    float* __restrict__ num = out_tile + c * H * W;
    const float* __restrict__ dc = dn + c * kTile;
    for (int64_t w = 0; w < tw; ++w) num[w] /= dc[w];
  }
}
}  // namespace

torch::Tensor clsaAttendFused(const torch::Tensor& x_in, const torch::Tensor& geometry_in, const ClsaMlpWeights& mlp,
                              const std::vector<std::pair<int, int>>& offsets, float clamp_metres) {
  requireFloatCpu4d(x_in, "features");
  requireFloatCpu4d(geometry_in, "geometry");
  const auto x = x_in.contiguous();  // NCHW: a channel's row is contiguous along w
  const int64_t B = x.size(0), C = x.size(1), H = x.size(2), W = x.size(3);
  const int64_t N = static_cast<int64_t>(offsets.size());
  const auto& gs = geometry_in.sizes();
  if (gs[0] != B || gs[1] != 5 || gs[2] != H || gs[3] != W)
    throw Error("CLSA kernel: geometry must be B x 5 x H x W of the features");
  int64_t pad = 0;
  for (const auto& o : offsets) pad = std::max<int64_t>(pad, std::abs(o.second));
  // The geometry as rows per channel with zero columns around them, so that every
  // neighbour's values are read as contiguous runs, without a bounds test.
  const auto g = torch::constant_pad_nd(geometry_in.contiguous(), {pad, pad}, 0.0);
  const std::vector<float> zero_row(static_cast<std::size_t>(W + 2 * pad), 0.0f);
  const auto w0 = mlp.w0.contiguous(), b0 = mlp.b0.contiguous(), w1 = mlp.w1.contiguous(), b1 = mlp.b1.contiguous(),
             w2 = mlp.w2.contiguous(), b2 = mlp.b2.contiguous();
  const int64_t K = w0.size(0);  // hidden width
  if (N == 0 || w0.size(1) != 5 || w1.size(0) != K || w1.size(1) != K || w2.size(0) != C || w2.size(1) != K ||
      b0.numel() != K || b1.numel() != K || b2.numel() != C)
    throw Error("CLSA kernel: MLP weights do not match 5 -> hidden -> hidden -> channels");
  auto out = torch::empty({B, C, H, W}, x.options());
  const AttendProblem problem{x.data_ptr<float>(), g.data_ptr<float>(), zero_row.data(), out.data_ptr<float>(), C, H, W, K, pad,
                              w0.data_ptr<float>(), b0.data_ptr<float>(), w1.data_ptr<float>(), b1.data_ptr<float>(),
                              w2.data_ptr<float>(), b2.data_ptr<float>(), &offsets, clamp_metres};
  at::parallel_for(0, B * H, 1, [&](int64_t begin, int64_t end) {
    TileBuffers buffers(problem);
    for (int64_t row = begin; row < end; ++row)
      for (int64_t w0i = 0; w0i < W; w0i += kTile)
        attendTile(problem, row / H, row % H, w0i, std::min(kTile, W - w0i), buffers);
  });
  return out;
}

}  // namespace pcl_smac::net::detail
