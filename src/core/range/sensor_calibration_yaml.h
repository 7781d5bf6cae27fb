#pragma once
// The fitted parts of a sensor file (lasers, remission transfer): read, validated and
// written here so that sensor.cpp keeps the plain fields.

#include <yaml-cpp/yaml.h>

#include "pcl_smac/core/range/sensor.h"
#include "core/io/yaml_fields.h"

namespace pcl_smac {

/// Reads `lasers` and `remission_transfer` of a sensor file's root mapping into `sensor`
/// (absent keys leave the fields as they are). Throws pcl_smac::Error on a malformed entry.
void readSensorCalibration(const detail::YamlMap& root, SensorParams& sensor);

/// Throws pcl_smac::Error when the lasers or the remission transfer are out of range.
void validateSensorCalibration(const SensorParams& sensor);

}  // namespace pcl_smac
