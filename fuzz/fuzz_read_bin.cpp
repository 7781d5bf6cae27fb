// Fuzzes readBin (KITTI .bin scans): any file either reads as size/16 points carrying
// exactly the file's float bits, or fails with pcl_smac::Error. Any other exception,
// crash or sanitizer report is a bug.
#include <cstring>

#include "fuzz_support.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/formats.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static pcl_smac_fuzz::ScratchFile file(".bin");
  const std::string& path = file.write(data, size);
  pcl_smac::ScanLimits limits;
  limits.max_points = 256;  // exercises the limit check on larger inputs
  pcl_smac::Cloud cloud;
  try {
    pcl_smac::readBin(path, cloud, limits);
  } catch (const pcl_smac::Error&) {
    FUZZ_CHECK(size % 16 != 0 || size / 16 > limits.max_points);
    return 0;
  }
  FUZZ_CHECK(size % 16 == 0 && size / 16 <= limits.max_points);
  FUZZ_CHECK(cloud.size() == size / 16 && cloud.height == 1 && cloud.width == cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const float f[4] = {cloud[i].x, cloud[i].y, cloud[i].z, cloud[i].intensity};
    FUZZ_CHECK(std::memcmp(f, data + 16 * i, 16) == 0);
  }
  return 0;
}
