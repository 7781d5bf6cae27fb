// Runs the built smac_score_model with the shipped model on one simulated scan: by default
// the scan is cast with the sensor stored in the model; --sim-sensor casts it with another
// sensor (another simulator), and a sensor file that cannot be read is refused by name.
#include <filesystem>
#include <fstream>
#include <regex>

#include <gtest/gtest.h>

#include "test_support.h"
#include "tools/tool_runner.h"

namespace fs = std::filesystem;
using pcl_smac_test::runTool;
using pcl_smac_test::ScratchDir;

namespace {
const std::string kModel = std::string(PCL_SMAC_SOURCE_DIR) + "/data/models/default.smac";

// The "simulated ... PQ x" line of a run's output.
std::string simulatedLine(const std::string& output) {
  std::smatch m;
  return std::regex_search(output, m, std::regex(R"(simulated \(seeds [0-9]+\.\.\): 1 scans  PQ [^\n]*)")) ? m.str() : "";
}
}  // namespace

TEST(SmacScoreModel, SimSensorCastsTheScansWithAnotherSensor) {
  if (!fs::exists(pcl_smac_test::toolPath("smac_score_model"))) GTEST_SKIP() << "smac_score_model is not built";
  const auto own = runTool("smac_score_model", {kModel, "--sim", "1", "--sim-seed", "5", "--threads", "1"});
  ASSERT_EQ(own.exit_code, 0) << own.output;
  // The spec-sheet HDL-64E: other lasers, no fitted drop or remission, so another scan.
  const auto spec = runTool("smac_score_model",
                            {kModel, "--sim", "1", "--sim-seed", "5", "--threads", "1", "--sim-sensor", "hdl64-spec"});
  ASSERT_EQ(spec.exit_code, 0) << spec.output;
  ASSERT_FALSE(simulatedLine(own.output).empty()) << own.output;
  ASSERT_FALSE(simulatedLine(spec.output).empty()) << spec.output;
  EXPECT_NE(simulatedLine(own.output), simulatedLine(spec.output));
}

TEST(SmacScoreModel, RefusesASimSensorFileItCannotRead) {
  if (!fs::exists(pcl_smac_test::toolPath("smac_score_model"))) GTEST_SKIP() << "smac_score_model is not built";
  const ScratchDir dir;
  const std::string bad = dir.file("bad_sensor.yaml");
  std::ofstream(bad) << "height: 4\nlasers:\n  - [1.0, 0.1, 0, 0]\n";
  const auto r = runTool("smac_score_model", {kModel, "--sim", "1", "--threads", "1", "--sim-sensor", bad});
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(bad), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("needs 6 numbers"), std::string::npos) << r.output;
}
