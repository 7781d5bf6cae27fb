// Fuzzes PanopticParams::parse (the pipeline's YAML parameters): malformed text must end
// in pcl_smac::Error; accepted parameters must build their instance backend against the
// bundled class table (or be refused with pcl_smac::Error, e.g. for a class name that is
// not a thing class) and cluster a small fixed scene in bounded time and memory.
#include <cmath>

#include "fuzz_support.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/cluster/instance_backends.h"
#include "pcl_smac/core/pipeline/panoptic_pipeline.h"

namespace {

// The class table the per-class names resolve against (the bundled SemanticKITTI one).
const pcl_smac::ClassConfig& classes() {
  static const pcl_smac::ClassConfig table = pcl_smac::ClassConfig::loadDefault();
  return table;
}

const pcl_smac::ForegroundPoints& scene() {
  static const pcl_smac::ForegroundPoints points = [] {
    pcl_smac::ForegroundPoints p;
    for (int i = 0; i < 40; ++i) {
      const float cx = (i % 3) * 4.0f, cy = (i % 2) * 3.0f;
      const float x = cx + 0.1f * std::sin(i * 1.7f), y = cy + 0.1f * std::cos(i * 2.3f);
      p.push(x, y, x + 0.3f, y - 0.2f, -1.0f + 0.05f * i, 1 + i % 3);
    }
    return p;
  }();
  return points;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  pcl_smac::PanopticParams params;
  try {
    params = pcl_smac::PanopticParams::parse(text, "fuzz.yaml");
  } catch (const pcl_smac::Error& e) {
    FUZZ_CHECK(std::string(e.what()).rfind("fuzz.yaml: ", 0) == 0);  // errors name the source
    return 0;
  }
  std::unique_ptr<pcl_smac::InstanceBackend> backend;
  try {
    backend = pcl_smac::makeInstanceBackend(params.instance, classes());
  } catch (const pcl_smac::Error&) {
    return 0;
  }
  FUZZ_CHECK(backend != nullptr);
  std::vector<std::uint32_t> ids;
  try {
    ids = backend->cluster(scene());
  } catch (const pcl_smac::Error&) {
    return 0;
  }
  FUZZ_CHECK(ids.size() == scene().size());
  for (std::uint32_t id : ids) FUZZ_CHECK(id <= scene().size());
  return 0;
}
