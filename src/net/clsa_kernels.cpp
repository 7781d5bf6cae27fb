// Fused forward kernels of the CLSA convolution (see clsa_kernels.h).
#include "clsa_kernels.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <ATen/Parallel.h>

#include "pcl_smac/core/error.h"

namespace pcl_smac::net::detail {
namespace {
constexpr auto kCL = at::MemoryFormat::ChannelsLast;

torch::Tensor channelsLastFloat(const torch::Tensor& t, const char* what) {
  if (t.dim() != 4 || t.scalar_type() != torch::kFloat || !t.device().is_cpu())
    throw Error(std::string("CLSA kernel: ") + what + " must be a 4-d float CPU tensor");
  return t.contiguous(kCL);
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

torch::Tensor stackedRelativeGeometry(const torch::Tensor& geometry_in, const std::vector<std::pair<int, int>>& offsets,
                                      float clamp_metres) {
  const auto g = channelsLastFloat(geometry_in, "geometry");
  const int64_t B = g.size(0), G = g.size(1), H = g.size(2), W = g.size(3);
  if (G != 5) throw Error("CLSA kernel: geometry must have 5 channels");
  const int64_t N = static_cast<int64_t>(offsets.size());
  auto out = torch::empty({N * B, G, H, W}, g.options().memory_format(kCL));
  const float* src = g.data_ptr<float>();
  float* dst = out.data_ptr<float>();
  // Channels-last: element (b, c, h, w) at ((b * H + h) * W + w) * 5 + c.
  at::parallel_for(0, N * B * H, 1, [&](int64_t begin, int64_t end) {
    for (int64_t row = begin; row < end; ++row) {
      const int64_t i = row / (B * H), b = (row / H) % B, h = row % H;
      const int di = offsets[i].first, dj = offsets[i].second;
      const int64_t nh = h + di;
      const float* centre_row = src + (b * H + h) * W * G;
      float* o = dst + ((i * B + b) * H + h) * W * G;
      for (int64_t w = 0; w < W; ++w, o += G) {
        const float* c = centre_row + w * G;
        const int64_t nw = w + dj;
        if (nh < 0 || nh >= H || nw < 0 || nw >= W) {  // the zero padding: no neighbour
          for (int k = 0; k < 5; ++k) o[k] = 0.0f;
          continue;
        }
        const float* n = src + ((b * H + nh) * W + nw) * G;
        const float both = c[4] * n[4];
        for (int k = 0; k < 4; ++k) o[k] = std::clamp((n[k] - c[k]) * both, -clamp_metres, clamp_metres);
        o[4] = n[4];
      }
    }
  });
  return out;
}

torch::Tensor attendNeighbourhood(const torch::Tensor& x_in, const torch::Tensor& logits_in,
                                  const std::vector<std::pair<int, int>>& offsets) {
  const auto x = channelsLastFloat(x_in, "features");
  const auto l = channelsLastFloat(logits_in, "logits");
  const int64_t B = x.size(0), C = x.size(1), H = x.size(2), W = x.size(3);
  const int64_t N = static_cast<int64_t>(offsets.size());
  if (N == 0 || l.size(0) != N * B || l.size(1) != C || l.size(2) != H || l.size(3) != W)
    throw Error("CLSA kernel: logits must be (neighbours * B) x C x H x W of the features");
  auto out = torch::empty({B, C, H, W}, x.options().memory_format(kCL));
  const float* xs = x.data_ptr<float>();
  const float* ls = l.data_ptr<float>();
  float* os = out.data_ptr<float>();
  const int64_t plane = B * H * W * C;                                // one neighbour's logits
  // One image row at a time: in channels-last memory a row of every neighbour's logits
  // and of the shifted features is one contiguous run of W * C floats (the shift by dj
  // moves the run by dj * C), so each loop below is long, branch-free and vectorised.
  const int64_t run = W * C;
  at::parallel_for(0, B * H, 1, [&](int64_t begin, int64_t end) {
    std::vector<float> max_buffer(run), den_buffer(run), e_buffer(run);
    float* __restrict__ m = max_buffer.data();
    float* __restrict__ den = den_buffer.data();
    float* __restrict__ e = e_buffer.data();
    for (int64_t row = begin; row < end; ++row) {
      const int64_t b = row / H, h = row % H;
      const int64_t p = (b * H + h) * run;
      float* __restrict__ num = os + p;
      const float* __restrict__ l0 = ls + p;
      for (int64_t k = 0; k < run; ++k) m[k] = l0[k];
      for (int64_t i = 1; i < N; ++i) {
        const float* __restrict__ li = ls + i * plane + p;
        for (int64_t k = 0; k < run; ++k) m[k] = std::max(m[k], li[k]);
      }
      for (int64_t k = 0; k < run; ++k) num[k] = den[k] = 0.0f;
      for (int64_t i = 0; i < N; ++i) {
        const float* __restrict__ li = ls + i * plane + p;
        for (int64_t k = 0; k < run; ++k) e[k] = expNonPositive(li[k] - m[k]);
        for (int64_t k = 0; k < run; ++k) den[k] += e[k];
        const int64_t nh = h + offsets[i].first, dj = offsets[i].second;
        if (nh < 0 || nh >= H) continue;  // the whole row's neighbours are padding (zero)
        // Columns w whose neighbour w + dj is inside the image: [w0, w1).
        const int64_t w0 = std::max<int64_t>(0, -dj), w1 = std::min<int64_t>(W, W - dj);
        if (w1 <= w0) continue;
        const float* __restrict__ xi = xs + ((b * H + nh) * W + w0 + dj) * C;
        float* __restrict__ target = num + w0 * C;
        const float* __restrict__ ei = e + w0 * C;
        for (int64_t k = 0, n = (w1 - w0) * C; k < n; ++k) target[k] += ei[k] * xi[k];
      }
      for (int64_t k = 0; k < run; ++k) num[k] /= den[k];
    }
  });
  return out;
}

}  // namespace pcl_smac::net::detail
