// A downstream program: reads the installed class table and projects a tiny cloud.
#include <cstdio>

#include <pcl_smac/core/class_config.h>
#include <pcl_smac/core/range/range_projection.h>

int main() {
  const pcl_smac::ClassConfig config = pcl_smac::ClassConfig::loadDefault();
  pcl_smac::Cloud cloud;
  pcl::PointXYZI p;
  p.x = 10.0f;
  p.y = 0.0f;
  p.z = -1.0f;
  p.intensity = 0.5f;
  cloud.push_back(p);
  const auto image = pcl_smac::RangeProjection(pcl_smac::SensorParams::hdl64()).project(cloud);
  std::printf("classes=%d things=%zu pixel=%d\n", config.numClasses(), config.thingIds().size(),
              image.point_pixel[0]);
  return image.point_pixel[0] >= 0 ? 0 : 1;
}
