#include "pcl_smac/core/io/limits.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>

namespace pcl_smac {

ScanLimits ScanLimits::defaults() {
  ScanLimits limits;
  if (const char* env = std::getenv("PCL_SMAC_MAX_POINTS")) {
    char* end = nullptr;
    errno = 0;
    const unsigned long long v = std::strtoull(env, &end, 10);
    if (errno == 0 && end != env && *end == '\0' && v > 0 && env[0] != '-')
      limits.max_points = static_cast<std::size_t>(
          std::min<unsigned long long>(v, ScanLimits::kAbsoluteMaxPoints));
  }
  return limits;
}

}  // namespace pcl_smac
