// A model file carries its whole sensor: a model trained on a sensor file (fitted lasers,
// ray drop, remission transfer, another image width) reads back with that sensor, so that the
// tools which simulate scans for it cast what it was trained on.
#include <fstream>
#include <functional>
#include <iterator>

#include <gtest/gtest.h>

#include "pcl_smac/core/error.h"
#include "pcl_smac/net/model_io.h"
#include "test_support.h"

using namespace pcl_smac;
using namespace pcl_smac::net;

using pcl_smac_test::expectErrorContaining;

namespace {
std::string tempPath(const std::string& name) { return pcl_smac_test::processScratchFile(name); }

// A sensor no preset describes: every field off its default, doubles that need 17 digits.
SensorParams fittedSensor() {
  SensorParams s = SensorParams::hdl64();
  s.name = "my-hdl64-1024";
  s.width = 1024;
  s.min_range = 1.1;
  s.max_range = 95.5;
  s.mount_height = 1.7312345678901234;
  s.mount_pitch_deg = -0.3;
  s.mount_roll_deg = 0.2;
  s.range_noise_std = 0.015;
  s.dropout_rate = 0.011;
  s.drop_run_length = 8.7;
  s.remission_parity = 0.097;
  s.intensity_scale = 0.5;
  s.row_assignment = RowAssignment::kLaserMedian;
  for (int i = 0; i < s.height; ++i) {
    LaserGeometry l;
    l.elevation_deg = 2.5 - 0.41 * i + 1e-13 * i;
    l.origin_z = i < 32 ? 0.2 : 0.11;
    l.sin_deg = -0.01 * i;
    l.cos_deg = 0.003 * i;
    l.firings = 2000 + i;
    l.drop_rate = 0.001 * i;
    l.sector_drop = {0.1, 0.2 + 0.001 * i, 0.0, 0.5};
    l.remission_gain = 0.7 + 0.01 * i;
    s.lasers.push_back(l);
  }
  s.remission_transfer[10] = RemissionTransfer{{0.0, 0.1, 0.3}, {0.0, 0.05, 0.9}};
  s.remission_transfer[40] = RemissionTransfer{{0.0, 1.0}, {0.1, 0.7}};
  s.remission_by_range = {{2.5, 0.9412345678901234, 0.04}, {32.5, 0.81, 0.152}, {77.5, 0.3, 0.9}};
  return s;
}

void expectSameSensor(const SensorParams& a, const SensorParams& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.height, b.height);
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.fov_up_deg, b.fov_up_deg);
  EXPECT_EQ(a.fov_down_deg, b.fov_down_deg);
  EXPECT_EQ(a.min_range, b.min_range);
  EXPECT_EQ(a.max_range, b.max_range);
  EXPECT_EQ(a.mount_height, b.mount_height);
  EXPECT_EQ(a.mount_pitch_deg, b.mount_pitch_deg);
  EXPECT_EQ(a.mount_roll_deg, b.mount_roll_deg);
  EXPECT_EQ(a.range_noise_std, b.range_noise_std);
  EXPECT_EQ(a.dropout_rate, b.dropout_rate);
  EXPECT_EQ(a.drop_run_length, b.drop_run_length);
  EXPECT_EQ(a.remission_parity, b.remission_parity);
  EXPECT_EQ(a.intensity_scale, b.intensity_scale);
  EXPECT_EQ(a.row_assignment, b.row_assignment);
  EXPECT_EQ(a.beam_elevations_deg, b.beam_elevations_deg);
  ASSERT_EQ(a.lasers.size(), b.lasers.size());
  for (std::size_t i = 0; i < a.lasers.size(); ++i) {
    EXPECT_EQ(a.lasers[i].elevation_deg, b.lasers[i].elevation_deg) << "laser " << i;
    EXPECT_EQ(a.lasers[i].origin_z, b.lasers[i].origin_z) << "laser " << i;
    EXPECT_EQ(a.lasers[i].remission_gain, b.lasers[i].remission_gain) << "laser " << i;
    EXPECT_EQ(a.lasers[i].sin_deg, b.lasers[i].sin_deg) << "laser " << i;
    EXPECT_EQ(a.lasers[i].cos_deg, b.lasers[i].cos_deg) << "laser " << i;
    EXPECT_EQ(a.lasers[i].firings, b.lasers[i].firings) << "laser " << i;
    EXPECT_EQ(a.lasers[i].drop_rate, b.lasers[i].drop_rate) << "laser " << i;
    EXPECT_EQ(a.lasers[i].sector_drop, b.lasers[i].sector_drop) << "laser " << i;
  }
  ASSERT_EQ(a.remission_transfer.size(), b.remission_transfer.size());
  for (const auto& [id, t] : a.remission_transfer) {
    ASSERT_EQ(b.remission_transfer.count(id), 1u) << "class " << id;
    EXPECT_EQ(t.from, b.remission_transfer.at(id).from) << "class " << id;
    EXPECT_EQ(t.to, b.remission_transfer.at(id).to) << "class " << id;
  }
  ASSERT_EQ(a.remission_by_range.size(), b.remission_by_range.size());
  for (std::size_t i = 0; i < a.remission_by_range.size(); ++i) {
    EXPECT_EQ(a.remission_by_range[i].range, b.remission_by_range[i].range) << "row " << i;
    EXPECT_EQ(a.remission_by_range[i].gain, b.remission_by_range[i].gain) << "row " << i;
    EXPECT_EQ(a.remission_by_range[i].zero, b.remission_by_range[i].zero) << "row " << i;
  }
}

ModelInfo infoWith(const SensorParams& sensor) {
  ModelInfo info;
  info.config.base_width = 4;
  info.sensor = sensor;
  return info;
}

std::string modelBytes(const SensorParams& sensor) {
  ModelInfo info = infoWith(sensor);
  SmacNet net(info.config);
  return serializeModel(net, info);
}

// `bytes` with the header line of `key` replaced by `line` (removed when `line` is empty).
std::string withHeaderLine(std::string bytes, const std::string& key, const std::string& line) {
  const auto at = bytes.find("\n" + key + " ");
  EXPECT_NE(at, std::string::npos) << key;
  if (at == std::string::npos) return bytes;
  const auto end = bytes.find('\n', at + 1);
  bytes.replace(at + 1, end - at, line.empty() ? "" : line + "\n");
  return bytes;
}

}  // namespace

TEST(ModelSensor, AFittedSensorReadsBackExactly) {
  const SensorParams sensor = fittedSensor();
  const std::string path = tempPath("fitted.smac");
  ModelInfo info = infoWith(sensor);
  SmacNet net(info.config);
  saveModel(path, net, info);
  expectSameSensor(sensor, readModel(path).info.sensor);
  SensorParams by_rank = sensor;
  by_rank.row_assignment = RowAssignment::kLaserRank;
  saveModel(path, net, infoWith(by_rank));
  expectSameSensor(by_rank, readModel(path).info.sensor);
}

TEST(ModelSensor, TheInstalledFittedPresetAtAnotherWidthKeepsItsLasers) {
  SensorParams sensor;
  try {
    sensor = SensorParams::preset("hdl64");
  } catch (const Error& e) {
    GTEST_SKIP() << "no installed fitted sensor: " << e.what();
  }
  ASSERT_FALSE(sensor.lasers.empty());
  sensor.width = 1024;
  sensor.name = "hdl64-1024";  // not a preset name: the lasers must come from the file itself
  expectSameSensor(sensor, parseModel(modelBytes(sensor), "w1024.smac").info.sensor);
}

TEST(ModelSensor, AnOlderHeaderStillReadsTheNamedPreset) {
  SensorParams spec = SensorParams::hdl64();
  spec.name = "hdl64-spec";
  spec.width = 1024;
  std::string bytes = modelBytes(spec);
  for (const char* key : {"sensor_min_range", "sensor_max_range", "sensor_mount_height", "sensor_mount_pitch_deg",
                          "sensor_mount_roll_deg", "sensor_range_noise_std", "sensor_dropout_rate",
                          "sensor_beam_elevations_deg", "sensor_lasers", "sensor_laser_sectors",
                          "sensor_laser_sector_drop"})
    bytes = withHeaderLine(bytes, key, "");
  const SensorParams read = parseModel(bytes, "old.smac").info.sensor;
  EXPECT_EQ(read.width, 1024);
  EXPECT_EQ(read.beam_elevations_deg, SensorParams::hdl64().beam_elevations_deg);
  EXPECT_TRUE(read.lasers.empty());
}

TEST(ModelSensor, MalformedSensorFieldsAreErrorsNamingTheFile) {
  const std::string bytes = modelBytes(fittedSensor());
  expectErrorContaining([&] { parseModel(withHeaderLine(bytes, "sensor_lasers", "sensor_lasers 1,2,3,4,5"), "m.smac"); },
                        "m.smac", "6 values per laser");
  expectErrorContaining([&] { parseModel(withHeaderLine(bytes, "sensor_laser_sectors", "sensor_laser_sectors 3"), "m.smac"); },
                        "m.smac", "sensor_laser_sector_drop");
  expectErrorContaining([&] { parseModel(withHeaderLine(bytes, "sensor_max_range", "sensor_max_range nan"), "m.smac"); },
                        "m.smac", "sensor_max_range");
  expectErrorContaining(
      [&] { parseModel(withHeaderLine(bytes, "sensor_remission_transfer_10", "sensor_remission_transfer_10 0,0.5,1"), "m.smac"); },
      "m.smac", "sensor_remission_transfer_10");
  expectErrorContaining(
      [&] { parseModel(withHeaderLine(bytes, "sensor_remission_by_range", "sensor_remission_by_range 2.5,0.9"), "m.smac"); },
      "m.smac", "3 values per row");
  expectErrorContaining(
      [&] { parseModel(withHeaderLine(bytes, "sensor_remission_by_range", "sensor_remission_by_range 2.5,0.9,1.5"), "m.smac"); },
      "m.smac", "zero must be within");
  expectErrorContaining([&] { parseModel(withHeaderLine(bytes, "sensor_laser_rows", "sensor_laser_rows 3"), "m.smac"); },
                        "m.smac", "sensor_laser_rows must be 0, 1 or 2");
  // Fewer lasers than image rows: the sensor's own check, reported against the file.
  expectErrorContaining([&] { parseModel(withHeaderLine(bytes, "sensor_height", "sensor_height 65"), "m.smac"); },
                        "m.smac", "model header");
}
