#include "pcl_smac/core/bev/sma.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <string>

#include "pcl_smac/core/error.h"

namespace pcl_smac {
namespace {

// Cells are stored in ascending (y, x) order (rows contiguous). This also keeps a
// column order (ascending (x, y)) and the row / column segments, so that every window is
// a contiguous range of one of the two orders, found by binary search.
struct WindowIndex {
  const BevGrid& grid;
  std::vector<std::uint32_t> col_order;   // cells by (x, y)
  std::vector<std::size_t> row_begin, row_end;  // per cell: its row segment (row order)
  std::vector<std::size_t> col_begin, col_end;  // per cell: its column segment (column order)
  std::vector<std::int32_t> row_y;        // distinct y of the rows
  std::vector<std::size_t> row_start;     // first cell of each row (+ end sentinel)

  explicit WindowIndex(const BevGrid& g) : grid(g) {
    const std::size_t n = g.cellCount();
    col_order.resize(n);
    std::iota(col_order.begin(), col_order.end(), 0u);
    std::sort(col_order.begin(), col_order.end(), [&](std::uint32_t a, std::uint32_t b) {
      const auto &ca = g.coord(a), &cb = g.coord(b);
      return ca.x != cb.x ? ca.x < cb.x : ca.y < cb.y;
    });
    row_begin.resize(n);
    row_end.resize(n);
    for (std::size_t s = 0; s < n;) {
      std::size_t e = s;
      while (e < n && g.coord(e).y == g.coord(s).y) ++e;
      row_y.push_back(g.coord(s).y);
      row_start.push_back(s);
      for (std::size_t c = s; c < e; ++c) {
        row_begin[c] = s;
        row_end[c] = e;
      }
      s = e;
    }
    row_start.push_back(n);
    col_begin.resize(n);
    col_end.resize(n);
    for (std::size_t s = 0; s < n;) {
      std::size_t e = s;
      while (e < n && g.coord(col_order[e]).x == g.coord(col_order[s]).x) ++e;
      for (std::size_t r = s; r < e; ++r) {
        col_begin[col_order[r]] = s;
        col_end[col_order[r]] = e;
      }
      s = e;
    }
  }

  // First position in [b, e) of the row order whose x >= x0.
  std::size_t rowLower(std::size_t b, std::size_t e, std::int32_t x0) const {
    while (b < e) {
      const std::size_t m = (b + e) / 2;
      if (grid.coord(m).x < x0) b = m + 1; else e = m;
    }
    return b;
  }
  // First position in [b, e) of the column order whose y >= y0.
  std::size_t colLower(std::size_t b, std::size_t e, std::int32_t y0) const {
    while (b < e) {
      const std::size_t m = (b + e) / 2;
      if (grid.coord(col_order[m]).y < y0) b = m + 1; else e = m;
    }
    return b;
  }

  // Calls row_range(b, e) for each row-order range and col_range(b, e) for each
  // column-order range that make up the window `box` (sma_windows.h) of cell c: a window
  // one column wide is one range of the column order, one a row high one range of the row
  // order, any other one range of the row order per row it spans.
  template <typename RowFn, typename ColFn>
  void window(std::size_t c, const SmaWindowBox& box, RowFn row_range, ColFn col_range) const {
    const BevCellCoord& u = grid.coord(c);
    if (box.oneColumn()) {
      col_range(colLower(col_begin[c], col_end[c], u.y + box.dy_min),
                colLower(col_begin[c], col_end[c], u.y + box.dy_max + 1));
      return;
    }
    if (box.oneRow()) {
      row_range(rowLower(row_begin[c], row_end[c], u.x + box.dx_min),
                rowLower(row_begin[c], row_end[c], u.x + box.dx_max + 1));
      return;
    }
    auto it = std::lower_bound(row_y.begin(), row_y.end(), u.y + box.dy_min);
    for (; it != row_y.end() && *it <= u.y + box.dy_max; ++it) {
      const std::size_t row = static_cast<std::size_t>(it - row_y.begin());
      const std::size_t b = rowLower(row_start[row], row_start[row + 1], u.x + box.dx_min);
      const std::size_t e = rowLower(b, row_start[row + 1], u.x + box.dx_max + 1);
      row_range(b, e);
    }
  }
};

std::vector<SmaWindowBox> windowBoxes(int kernel_size) {
  std::vector<SmaWindowBox> boxes;
  for (int d = 0; d < kSmaDirections; ++d) boxes.push_back(smaWindowBox(d, kernel_size));
  return boxes;
}

}  // namespace

SmaWindows smaWindows(const BevGrid& grid, int kernel_size) {
  checkSmaKernel(kernel_size);
  const WindowIndex index(grid);
  const std::vector<SmaWindowBox> boxes = windowBoxes(kernel_size);
  SmaWindows out;
  const std::size_t n = grid.cellCount();
  out.begin.reserve(n * kSmaDirections + 1);
  out.begin.push_back(0);
  for (std::size_t c = 0; c < n; ++c)
    for (int d = 0; d < kSmaDirections; ++d) {
      index.window(
          c, boxes[d],
          [&](std::size_t b, std::size_t e) {
            for (std::size_t p = b; p < e; ++p) out.cells.push_back(static_cast<std::uint32_t>(p));
          },
          [&](std::size_t b, std::size_t e) {
            for (std::size_t p = b; p < e; ++p) out.cells.push_back(index.col_order[p]);
          });
      out.begin.push_back(out.cells.size());
    }
  return out;
}

std::vector<float> smaCentres(const BevGrid& grid, int kernel_size) {
  checkSmaKernel(kernel_size);
  const WindowIndex index(grid);
  const std::vector<SmaWindowBox> boxes = windowBoxes(kernel_size);
  const std::size_t n = grid.cellCount();
  // Prefix sums of the cell means in row order and in column order.
  std::vector<double> rx(n + 1, 0.0), ry(n + 1, 0.0), cx(n + 1, 0.0), cy(n + 1, 0.0);
  for (std::size_t p = 0; p < n; ++p) {
    rx[p + 1] = rx[p] + grid.meanX(p);
    ry[p + 1] = ry[p] + grid.meanY(p);
    const std::uint32_t c = index.col_order[p];
    cx[p + 1] = cx[p] + grid.meanX(c);
    cy[p + 1] = cy[p] + grid.meanY(c);
  }
  std::vector<float> out(n * kSmaDirections * 2);
  for (std::size_t c = 0; c < n; ++c)
    for (int d = 0; d < kSmaDirections; ++d) {
      double sx = 0.0, sy = 0.0;
      std::size_t count = 0;
      index.window(
          c, boxes[d],
          [&](std::size_t b, std::size_t e) {
            sx += rx[e] - rx[b];
            sy += ry[e] - ry[b];
            count += e - b;
          },
          [&](std::size_t b, std::size_t e) {
            sx += cx[e] - cx[b];
            sy += cy[e] - cy[b];
            count += e - b;
          });
      out[(c * kSmaDirections + d) * 2] = static_cast<float>(sx / static_cast<double>(count));
      out[(c * kSmaDirections + d) * 2 + 1] = static_cast<float>(sy / static_cast<double>(count));
    }
  return out;
}

std::vector<float> smaAttend(const std::vector<float>& centres, const std::vector<float>& logits,
                             std::size_t n) {
  if (centres.size() != n * kSmaDirections * 2) throw Error("SMA: centres must hold n x 5 x 2 floats");
  if (!logits.empty() && logits.size() != n * kSmaDirections)
    throw Error("SMA: logits must hold n x 5 floats, got " + std::to_string(logits.size()) + " for " +
                std::to_string(n) + " cells");
  std::vector<float> out(n * 2);
  for (std::size_t c = 0; c < n; ++c) {
    float w[kSmaDirections];
    if (logits.empty()) {
      std::fill(w, w + kSmaDirections, 1.0f / kSmaDirections);
    } else {
      const float* l = &logits[c * kSmaDirections];
      const float m = *std::max_element(l, l + kSmaDirections);
      float sum = 0.0f;
      for (int d = 0; d < kSmaDirections; ++d) sum += (w[d] = std::exp(l[d] - m));
      for (int d = 0; d < kSmaDirections; ++d) w[d] /= sum;
    }
    float x = 0.0f, y = 0.0f;
    for (int d = 0; d < kSmaDirections; ++d) {
      x += w[d] * centres[(c * kSmaDirections + d) * 2];
      y += w[d] * centres[(c * kSmaDirections + d) * 2 + 1];
    }
    out[2 * c] = x;
    out[2 * c + 1] = y;
  }
  return out;
}

std::vector<float> sparseMultiDirectionalAttention(const BevGrid& grid, const std::vector<float>& logits,
                                                   const SmaParams& params) {
  return smaAttend(smaCentres(grid, params.kernel_size), logits, grid.cellCount());
}

std::vector<float> sparseMultiDirectionalAttention(const BevGrid& grid, const std::vector<float>& logits,
                                                   const std::vector<int>& cell_kernel) {
  const std::size_t n = grid.cellCount();
  if (cell_kernel.size() != n)
    throw Error("SMA: " + std::to_string(cell_kernel.size()) + " kernel sizes for " + std::to_string(n) + " cells");
  for (const int k : cell_kernel)
    if (k != 0) checkSmaKernel(k);
  std::vector<float> out = grid.meanPositions();  // K = 0
  const std::set<int> sizes(cell_kernel.begin(), cell_kernel.end());
  for (const int k : sizes) {
    if (k == 0) continue;
    const std::vector<float> attended = sparseMultiDirectionalAttention(grid, logits, SmaParams{k});
    for (std::size_t c = 0; c < n; ++c)
      if (cell_kernel[c] == k) out[2 * c] = attended[2 * c], out[2 * c + 1] = attended[2 * c + 1];
  }
  return out;
}

}  // namespace pcl_smac
