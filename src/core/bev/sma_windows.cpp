#include "pcl_smac/core/bev/sma_windows.h"

#include <string>

#include "pcl_smac/core/error.h"

namespace pcl_smac {

void checkSmaKernel(int kernel_size) {
  if (kernel_size < 1) throw Error("SMA: kernel size must be >= 1, got " + std::to_string(kernel_size));
}

SmaWindowBox smaWindowBox(int direction, int kernel_size) {
  checkSmaKernel(kernel_size);
  const int k = kernel_size, h = kernel_size / 2;
  switch (direction) {
    case kSmaWest: return {0, 0, -k, 0};
    case kSmaEast: return {0, 0, 0, k};
    case kSmaNorth: return {-k, 0, 0, 0};
    case kSmaSouth: return {0, k, 0, 0};
    case kSmaCentre: return {-h, h, -h, h};
    default: throw Error("SMA: no direction " + std::to_string(direction));
  }
}

std::vector<SmaOffset> smaWindowOffsets(int direction, int kernel_size) {
  const SmaWindowBox box = smaWindowBox(direction, kernel_size);
  std::vector<SmaOffset> out;
  if (box.oneColumn() || box.oneRow()) {
    // An arm: from the cell (offset 0) outward to its far end.
    const int far = box.oneColumn() ? (box.dy_min < 0 ? box.dy_min : box.dy_max)
                                    : (box.dx_min < 0 ? box.dx_min : box.dx_max);
    const int step = far < 0 ? -1 : 1;
    for (int i = 0; i != far + step; i += step)
      out.push_back(box.oneColumn() ? SmaOffset{0, i} : SmaOffset{i, 0});
    return out;
  }
  for (int dx = box.dx_min; dx <= box.dx_max; ++dx)
    for (int dy = box.dy_min; dy <= box.dy_max; ++dy) out.push_back({dx, dy});
  return out;
}

}  // namespace pcl_smac
