// smac_train's simulator options: --ego-speed-max reaches the simulated training scans (two
// tiny runs that differ only in it train different weights) and is recorded in the model
// file, and so does --laser-gain-jitter; a value out of range, or a jitter that would do
// nothing, is refused before anything is written.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_support.h"
#include "tools/tool_runner.h"

namespace fs = std::filesystem;
using pcl_smac_test::runTool;
using pcl_smac_test::ScratchDir;

namespace {
const std::string kTrain = std::string(PCL_SMAC_TOOLS_DIR) + "/smac_train";

std::vector<std::string> tinyRun(const std::string& out) {
  // The fitted HDL-64E: simulated deskewed, so the ego's motion moves the points.
  return {"--out", out, "--steps", "2", "--batch", "1", "--crop", "64", "--scan-reuse", "1", "--width", "4",
          "--threads", "1", "--seed", "5", "--warmup", "1", "--validate-every", "0", "--val-scans", "0"};
}

std::string header(const std::string& model) {
  const std::string bytes = pcl_smac_test::fileBytes(model);
  return bytes.substr(0, bytes.find("\nend\n"));
}

/// Two tiny runs, without and with `option value`: both train, only the second records the
/// note `note`, and the weights differ (same seed and steps: only the scans differ).
void expectOptionReachesTheScansAndIsRecorded(const std::string& option, const std::string& value,
                                              const std::string& note) {
  const ScratchDir dir;
  const std::string plain = dir.file("plain"), with = dir.file("with");
  const auto a = runTool("smac_train", tinyRun(plain));
  ASSERT_EQ(a.exit_code, 0) << a.output;
  std::vector<std::string> args = tinyRun(with);
  args.insert(args.end(), {option, value});
  const auto b = runTool("smac_train", args);
  ASSERT_EQ(b.exit_code, 0) << b.output;
  EXPECT_EQ(header(plain + "/final.smac").find("note_" + note), std::string::npos);
  EXPECT_NE(header(with + "/final.smac").find("note_" + note + " " + value), std::string::npos);
  const std::string wa = pcl_smac_test::fileBytes(plain + "/final.smac"), wb = pcl_smac_test::fileBytes(with + "/final.smac");
  EXPECT_NE(wa.substr(wa.find("\nend\n")), wb.substr(wb.find("\nend\n")));
}

/// A tiny run with `extra` added is refused naming `option`, before anything is written.
void expectRefusedNaming(const std::vector<std::string>& extra, const std::string& option) {
  const ScratchDir dir;
  const std::string refused = dir.file("refused");
  std::vector<std::string> bad = tinyRun(refused);
  bad.insert(bad.end(), extra.begin(), extra.end());
  const auto c = runTool("smac_train", bad);
  EXPECT_NE(c.exit_code, 0) << c.output;
  EXPECT_NE(c.output.find(option), std::string::npos) << c.output;
  EXPECT_FALSE(fs::exists(refused));
}
}  // namespace

TEST(SmacTrainOptions, EgoSpeedMaxReachesTheSimulatorAndIsRecorded) {
  if (!fs::exists(kTrain)) GTEST_SKIP() << "smac_train is not built in this tree (" << kTrain << ")";
  expectOptionReachesTheScansAndIsRecorded("--ego-speed-max", "0", "ego_speed_max");
  expectRefusedNaming({"--ego-speed-max", "99"}, "--ego-speed-max");
}

TEST(SmacTrainOptions, LaserGainJitterReachesTheSimulatorAndIsRecorded) {
  if (!fs::exists(kTrain)) GTEST_SKIP() << "smac_train is not built in this tree (" << kTrain << ")";
  expectOptionReachesTheScansAndIsRecorded("--laser-gain-jitter", "0.5", "laser_gain_jitter");
  // Out of range, or a sensor without per-laser gains.
  expectRefusedNaming({"--laser-gain-jitter", "1.5"}, "--laser-gain-jitter");
  expectRefusedNaming({"--laser-gain-jitter", "0.2", "--sensor", "hdl64-spec"}, "--laser-gain-jitter");
  // Also with --scene, whose copy of the scene file used to be written before this check.
  const std::string scene = std::string(PCL_SMAC_SOURCE_DIR) + "/data/runs/f33/scene.yaml";
  ASSERT_TRUE(fs::exists(scene)) << scene;
  expectRefusedNaming({"--laser-gain-jitter", "0.2", "--sensor", "hdl64-spec", "--scene", scene}, "--laser-gain-jitter");
  // Without randomisation, or on real frames only, it would do nothing: refused, not ignored.
  expectRefusedNaming({"--laser-gain-jitter", "0.2", "--randomize", "false"}, "--randomize");
  expectRefusedNaming({"--laser-gain-jitter", "0.2", "--kitti", scene}, "--kitti");
}
