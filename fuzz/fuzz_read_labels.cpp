// Fuzzes readLabels (SemanticKITTI .label files). The first input byte picks the
// expected count (none, or 0..254), the rest is the file. Either the labels are the
// file's uint32 values, or pcl_smac::Error is thrown for a size / count mismatch.
#include <cstring>

#include "fuzz_support.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/core/class_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static pcl_smac_fuzz::ScratchFile file(".label");
  const long long expected = data[0] == 255 ? -1 : static_cast<long long>(data[0]);
  const std::uint8_t* body = data + 1;
  const std::size_t n = size - 1;
  const std::string& path = file.write(body, n);
  pcl_smac::ScanLimits limits;
  limits.max_points = 512;
  std::vector<std::uint32_t> labels;
  const bool should_pass = n % 4 == 0 && n / 4 <= limits.max_points &&
                           (expected < 0 || static_cast<long long>(n / 4) == expected);
  try {
    labels = pcl_smac::readLabels(path, expected, limits);
  } catch (const pcl_smac::Error&) {
    FUZZ_CHECK(!should_pass);
    return 0;
  }
  FUZZ_CHECK(should_pass);
  FUZZ_CHECK(labels.size() == n / 4);
  FUZZ_CHECK(labels.empty() || std::memcmp(labels.data(), body, n) == 0);
  for (std::uint32_t l : labels)
    FUZZ_CHECK(pcl_smac::encodePanoptic(pcl_smac::semanticOf(l), pcl_smac::instanceOf(l)) == l);
  return 0;
}
