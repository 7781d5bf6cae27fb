// Runs the built smac_model_info on the shipped model: the description names the sensor it
// was trained on and its projection (laser rows); a copy restamped with a sensor of the same
// image carries that sensor (and its projection), and a sensor of another image width is
// refused without writing anything; a copy with another
// remission input or other BatchNorm statistics says so, and unknown values are refused.
#include <filesystem>
#include <fstream>
#include <regex>
#include <vector>

#include <gtest/gtest.h>

#include "test_support.h"
#include "tools/tool_runner.h"

using pcl_smac_test::runTool;
using pcl_smac_test::ScratchDir;

namespace fs = std::filesystem;

namespace {
const std::string kModel = std::string(PCL_SMAC_SOURCE_DIR) + "/data/models/default.smac";

bool contains(const std::string& text, const std::string& needle) { return text.find(needle) != std::string::npos; }

std::string specSensorFile(const ScratchDir& dir, const std::string& name, int width) {
  const std::string path = dir.file(name);
  std::ofstream(path) << "base: hdl64-spec\nname: " << name << "\nwidth: " << width << "\n";
  return path;
}
}  // namespace

TEST(SmacModelInfo, DescribesTheShippedModelAndRestampsItsSensor) {
  if (!fs::exists(pcl_smac_test::toolPath("smac_model_info"))) GTEST_SKIP() << "smac_model_info is not built";
  const auto info = runTool("smac_model_info", {kModel});
  ASSERT_EQ(info.exit_code, 0) << info.output;
  EXPECT_TRUE(contains(info.output, "64 fitted lasers")) << info.output;
  EXPECT_TRUE(contains(info.output, "projection: laser rows")) << info.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(info.output, m, std::regex("64 x ([0-9]+) image"))) << info.output;
  const int width = std::stoi(m[1]);

  const ScratchDir dir;
  const std::string copy = dir.file("spec.smac");
  const auto stamp = runTool("smac_model_info", {kModel, "--sensor", specSensorFile(dir, "same.yaml", width), "--out", copy});
  ASSERT_EQ(stamp.exit_code, 0) << stamp.output;
  const auto after = runTool("smac_model_info", {copy});
  ASSERT_EQ(after.exit_code, 0) << after.output;
  EXPECT_TRUE(contains(after.output, "0 fitted lasers")) << after.output;
  EXPECT_TRUE(contains(after.output, "projection: by elevation")) << after.output;
  EXPECT_TRUE(contains(after.output, "64 x " + std::to_string(width) + " image")) << after.output;
  EXPECT_TRUE(contains(after.output, "sensor_restamped: ")) << after.output;

  const std::string refused = dir.file("other.smac");
  const auto other =
      runTool("smac_model_info", {kModel, "--sensor", specSensorFile(dir, "half.yaml", width / 2), "--out", refused});
  EXPECT_NE(other.exit_code, 0) << other.output;
  EXPECT_TRUE(contains(other.output, "width " + std::to_string(width / 2))) << other.output;
  EXPECT_FALSE(fs::exists(refused));
}

namespace {
// A copy written with `flag` set to the value other than the shipped model's (of `values`,
// printed as "`label`: value") says so and notes the change (`note`); an unknown value is
// refused without writing anything, and the flag without --out is a usage error.
void expectCopySetting(const std::string& flag, const std::string& label, const std::string& note,
                       const std::vector<std::string>& values) {
  const auto info = runTool("smac_model_info", {kModel});
  ASSERT_EQ(info.exit_code, 0) << info.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(info.output, m, std::regex(label + ": ([a-z-]+)"))) << info.output;
  const std::string shipped = m[1];
  const std::string other = shipped == values[0] ? values[1] : values[0];

  const ScratchDir dir;
  const std::string copy = dir.file("other.smac");
  const auto set = runTool("smac_model_info", {kModel, flag, other, "--out", copy});
  ASSERT_EQ(set.exit_code, 0) << set.output;
  const auto after = runTool("smac_model_info", {copy});
  ASSERT_EQ(after.exit_code, 0) << after.output;
  EXPECT_TRUE(contains(after.output, label + ": " + other)) << after.output;
  EXPECT_TRUE(contains(after.output, note + ": " + other + " (was " + shipped + ")")) << after.output;

  const std::string refused = dir.file("bad.smac");
  const auto bad = runTool("smac_model_info", {kModel, flag, "brightest", "--out", refused});
  EXPECT_NE(bad.exit_code, 0) << bad.output;
  EXPECT_TRUE(contains(bad.output, "brightest")) << bad.output;
  EXPECT_FALSE(fs::exists(refused));
  const auto alone = runTool("smac_model_info", {kModel, flag, values[1]});
  EXPECT_NE(alone.exit_code, 0) << alone.output;
}
}  // namespace

TEST(SmacModelInfo, SetsTheRemissionInputOfACopyAndRefusesUnknownOnes) {
  if (!fs::exists(pcl_smac_test::toolPath("smac_model_info"))) GTEST_SKIP() << "smac_model_info is not built";
  expectCopySetting("--remission-input", "remission input", "remission_input_set", {"scan-mean", "per-pixel"});
}

TEST(SmacModelInfo, SetsTheBatchNormStatisticsOfACopyAndRefusesUnknownOnes) {
  if (!fs::exists(pcl_smac_test::toolPath("smac_model_info"))) GTEST_SKIP() << "smac_model_info is not built";
  expectCopySetting("--batch-norm-statistics", "BatchNorm statistics", "batch_norm_statistics_set", {"scan", "running"});
}
