#include <fstream>

#include <gtest/gtest.h>

#include "pcl_smac/core/error.h"
#include "pcl_smac/core/range/sensor.h"
#include "test_support.h"

using namespace pcl_smac;

TEST(Sensor, PresetsMatchTheirDatasets) {
  const SensorParams k = SensorParams::hdl64();
  EXPECT_EQ(k.height, 64);
  EXPECT_EQ(k.width, 2048);
  EXPECT_DOUBLE_EQ(k.fov_up_deg, 3.0);
  EXPECT_DOUBLE_EQ(k.fov_down_deg, -25.0);
  ASSERT_EQ(k.beamElevationsDeg().size(), 64u);
  EXPECT_DOUBLE_EQ(k.beamElevationsDeg().front(), 2.0);
  EXPECT_DOUBLE_EQ(k.beamElevationsDeg().back(), -24.8);
  // Non-uniform: the upper block is denser than the lower one.
  const auto e = k.beamElevationsDeg();
  EXPECT_LT(e[0] - e[1], e[40] - e[41]);
  const SensorParams n = SensorParams::hdl32();
  EXPECT_EQ(n.height, 32);
  EXPECT_EQ(n.width, 1024);
  EXPECT_EQ(SensorParams::vlp16().height, 16);
  EXPECT_EQ(SensorParams::os1_128().height, 128);
  for (const auto& name : SensorParams::presetNames()) EXPECT_NO_THROW(SensorParams::preset(name).validate());
}

TEST(Sensor, UnknownPresetListsTheKnownOnes) {
  try {
    SensorParams::preset("hdl65");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("hdl65"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("os1-128"), std::string::npos);
  }
}

TEST(Sensor, LoadsFromYamlOnTopOfAPreset) {
  pcl_smac_test::ScratchDir dir;
  const std::string path = dir.file("s.yaml");
  std::ofstream(path) << "base: hdl64\nname: cropped\nwidth: 1024\nfov_up_deg: 2.5\n";
  const SensorParams s = SensorParams::fromNameOrFile(path);
  EXPECT_EQ(s.name, "cropped");
  EXPECT_EQ(s.height, 64);
  EXPECT_EQ(s.width, 1024);
  EXPECT_DOUBLE_EQ(s.fov_up_deg, 2.5);
  EXPECT_DOUBLE_EQ(s.fov_down_deg, -25.0);
}

TEST(Sensor, BadYamlNamesTheFile) {
  pcl_smac_test::ScratchDir dir;
  const std::string path = dir.file("bad.yaml");
  std::ofstream(path) << "height: -3\n";
  try {
    SensorParams::load(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
  std::ofstream(path) << "height: [1, 2\n";
  EXPECT_THROW(SensorParams::load(path), Error);
  std::ofstream(path) << "width: lots\n";
  EXPECT_THROW(SensorParams::load(path), Error);
  EXPECT_THROW(SensorParams::load(dir.file("missing.yaml")), Error);
}

TEST(Sensor, BundledSensorFilesLoad) {
  for (const char* name : {"hdl64", "hdl32", "vlp16", "os1-128"}) {
    const std::string path = std::string(PCL_SMAC_SOURCE_DIR) + "/data/sensors/" + name + ".yaml";
    const SensorParams s = SensorParams::load(path);
    const SensorParams p = SensorParams::preset(name);
    EXPECT_EQ(s.height, p.height) << path;
    EXPECT_EQ(s.width, p.width) << path;
  }
}
