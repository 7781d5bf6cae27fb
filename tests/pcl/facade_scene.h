#pragma once
// A small labelled scene for the facade tests: road around the sensor, two cars and a
// person (HDL-64E field of view), with its ground-truth labels.
#include <cmath>
#include <vector>

#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/core/class_config.h"
#include "test_support.h"

namespace facade_test {

using Scene = pcl_smac_test::LabelledScan;

inline Scene smallScene() {
  Scene s;
  const auto add = [&](double r, double az, double el, std::uint32_t label) {
    s.add(r, az, el, label, static_cast<float>(0.1 + 0.001 * static_cast<double>(s.cloud.size() % 800)));
  };
  for (double az = -180; az < 180; az += 0.5)
    for (double el = -24; el <= -16; el += 0.8) add(1.73 / std::sin(-el * M_PI / 180.0), az, el, 40);
  for (double az = 10; az <= 30; az += 0.18)
    for (double el = -8; el <= 0; el += 0.42) add(10.0, az, el, pcl_smac::encodePanoptic(10, 1));
  for (double az = 70; az <= 90; az += 0.18)
    for (double el = -8; el <= 0; el += 0.42) add(10.0, az, el, pcl_smac::encodePanoptic(10, 2));
  for (double az = 49; az <= 51; az += 0.18)
    for (double el = -8; el <= 2; el += 0.42) add(9.0, az, el, pcl_smac::encodePanoptic(30, 3));
  s.cloud.width = static_cast<std::uint32_t>(s.cloud.size());
  s.cloud.height = 1;
  s.cloud.header.frame_id = "velodyne";
  s.cloud.header.stamp = 123456789;
  return s;
}

}  // namespace facade_test
