// Fuzzes SensorParams::load (sensor YAML files): malformed files end in pcl_smac::Error
// naming the file; a loaded sensor passes validate() and can build a projection.
#include "fuzz_support.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/range/range_projection.h"
#include "pcl_smac/core/range/sensor.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static pcl_smac_fuzz::ScratchFile file(".yaml");
  const std::string& path = file.write(data, size);
  pcl_smac::SensorParams sensor;
  try {
    sensor = pcl_smac::SensorParams::load(path);
  } catch (const pcl_smac::Error& e) {
    FUZZ_CHECK(std::string(e.what()).find(path) != std::string::npos);
    return 0;
  }
  sensor.validate();  // must not throw for a sensor load() accepted
  FUZZ_CHECK(sensor.height > 0 && sensor.width > 0);
  FUZZ_CHECK(static_cast<long long>(sensor.height) * sensor.width <= pcl_smac::SensorParams::kMaxImagePixels);
  FUZZ_CHECK(sensor.fovRad() > 0.0);
  const auto beams = sensor.beamElevationsDeg();
  FUZZ_CHECK(!beams.empty());
  // Project a handful of points on small images (large ones only cost time here).
  if (static_cast<long long>(sensor.height) * sensor.width <= (1 << 16)) {
    const pcl_smac::RangeProjection projection(sensor);
    pcl_smac::Cloud cloud;
    for (int i = 0; i < 8; ++i) {
      pcl::PointXYZI p;
      p.x = 1.0f + i;
      p.y = -2.0f + i;
      p.z = 0.3f * (i - 4);
      p.intensity = 0.5f;
      cloud.push_back(p);
    }
    const auto image = projection.project(cloud);
    for (auto px : image.point_pixel)
      FUZZ_CHECK(px >= 0 && static_cast<std::size_t>(px) < image.pixelCount());
  }
  return 0;
}
