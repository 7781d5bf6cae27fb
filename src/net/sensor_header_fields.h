#pragma once
/// \file sensor_header_fields.h
/// The sensor as model-file header fields (internal to the network library): every field of
/// SensorParams, fitted lasers and remission transfer included, so that a model trained on a
/// sensor file carries that sensor and the simulator-based tools cast what it was trained on.

#include <map>
#include <ostream>
#include <string>

#include "pcl_smac/core/range/sensor.h"

namespace pcl_smac::net::detail {

/// Writes `sensor` as "sensor_* value" lines, doubles to 17 significant digits (read back exactly).
void writeSensorFields(std::ostream& out, const SensorParams& sensor);

/// The sensor of a model header. A header with the complete fields (written by
/// writeSensorFields) gives exactly the sensor written; an older header, which names the sensor
/// and its image fields only, gives the named preset (the spec-sheet HDL-64E when the name is
/// unknown) with those fields. Throws pcl_smac::Error naming `source` on a missing, malformed
/// or out-of-range field.
SensorParams readSensorFields(const std::map<std::string, std::string>& fields, const std::string& source);

}  // namespace pcl_smac::net::detail
