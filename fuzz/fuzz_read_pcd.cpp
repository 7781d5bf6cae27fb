// Fuzzes readPcd (PCD through PCL's reader and our field conversion): every file
// either reads as a cloud whose size matches its width x height, or fails with
// pcl_smac::Error.
#include "fuzz_support.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/formats.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static pcl_smac_fuzz::ScratchFile file(".pcd");
  const std::string& path = file.write(data, size);
  pcl_smac::ScanLimits limits;
  limits.max_points = 4096;  // a header may not make us allocate more than this
  pcl_smac::Cloud cloud;
  try {
    pcl_smac::readPcd(path, cloud, limits);
  } catch (const pcl_smac::Error&) {
    return 0;
  }
  FUZZ_CHECK(cloud.size() <= limits.max_points);
  FUZZ_CHECK(cloud.size() == static_cast<std::size_t>(cloud.width) * cloud.height);
  return 0;
}
