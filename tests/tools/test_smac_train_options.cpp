// smac_train's simulator options: --ego-speed-max reaches the simulated training scans (two
// tiny runs that differ only in it train different weights) and is recorded in the model
// file, and so does --laser-gain-jitter; a value out of range is refused before anything is
// written.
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

std::string bytesOf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string header(const std::string& model) {
  const std::string bytes = bytesOf(model);
  return bytes.substr(0, bytes.find("\nend\n"));
}
}  // namespace

TEST(SmacTrainOptions, EgoSpeedMaxReachesTheSimulatorAndIsRecorded) {
  if (!fs::exists(kTrain)) GTEST_SKIP() << "smac_train is not built in this tree (" << kTrain << ")";
  const ScratchDir dir;
  const std::string fast = dir.file("fast"), still = dir.file("still");
  const auto a = runTool("smac_train", tinyRun(fast));
  ASSERT_EQ(a.exit_code, 0) << a.output;
  std::vector<std::string> args = tinyRun(still);
  args.insert(args.end(), {"--ego-speed-max", "0"});
  const auto b = runTool("smac_train", args);
  ASSERT_EQ(b.exit_code, 0) << b.output;
  EXPECT_EQ(header(fast + "/final.smac").find("ego_speed_max"), std::string::npos);
  EXPECT_NE(header(still + "/final.smac").find("note_ego_speed_max 0"), std::string::npos);
  // Same seed, same steps: only the scans differ, so the weights do.
  const std::string wa = bytesOf(fast + "/final.smac"), wb = bytesOf(still + "/final.smac");
  EXPECT_NE(wa.substr(wa.find("\nend\n")), wb.substr(wb.find("\nend\n")));

  const std::string refused = dir.file("refused");
  std::vector<std::string> bad = tinyRun(refused);
  bad.insert(bad.end(), {"--ego-speed-max", "99"});
  const auto c = runTool("smac_train", bad);
  EXPECT_NE(c.exit_code, 0) << c.output;
  EXPECT_NE(c.output.find("--ego-speed-max"), std::string::npos) << c.output;
  EXPECT_FALSE(fs::exists(refused));
}

TEST(SmacTrainOptions, LaserGainJitterReachesTheSimulatorAndIsRecorded) {
  if (!fs::exists(kTrain)) GTEST_SKIP() << "smac_train is not built in this tree (" << kTrain << ")";
  const ScratchDir dir;
  const std::string plain = dir.file("plain"), jittered = dir.file("jittered");
  const auto a = runTool("smac_train", tinyRun(plain));
  ASSERT_EQ(a.exit_code, 0) << a.output;
  std::vector<std::string> args = tinyRun(jittered);
  args.insert(args.end(), {"--laser-gain-jitter", "0.5"});
  const auto b = runTool("smac_train", args);
  ASSERT_EQ(b.exit_code, 0) << b.output;
  EXPECT_EQ(header(plain + "/final.smac").find("laser_gain_jitter"), std::string::npos);
  EXPECT_NE(header(jittered + "/final.smac").find("note_laser_gain_jitter 0.5"), std::string::npos);
  const std::string wa = bytesOf(plain + "/final.smac"), wb = bytesOf(jittered + "/final.smac");
  EXPECT_NE(wa.substr(wa.find("\nend\n")), wb.substr(wb.find("\nend\n")));

  // Out of range, or a sensor without per-laser gains: refused before anything is written.
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{"--laser-gain-jitter", "1.5"},
        std::vector<std::string>{"--laser-gain-jitter", "0.2", "--sensor", "hdl64-spec"}}) {
    const std::string refused = dir.file("refused");
    std::vector<std::string> bad = tinyRun(refused);
    bad.insert(bad.end(), extra.begin(), extra.end());
    const auto c = runTool("smac_train", bad);
    EXPECT_NE(c.exit_code, 0) << c.output;
    EXPECT_NE(c.output.find("--laser-gain-jitter"), std::string::npos) << c.output;
    EXPECT_FALSE(fs::exists(refused));
  }
}
