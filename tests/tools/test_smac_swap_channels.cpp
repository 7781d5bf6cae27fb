// Runs the built smac_swap_channels with the shipped model on one real labelled frame of
// ../shared/data (skipped when the data or the tool is absent): the baseline row, a swap
// row, and the refusal of an unknown swap.
#include <filesystem>
#include <regex>

#include <gtest/gtest.h>

#include "test_support.h"
#include "tools/tool_runner.h"

namespace fs = std::filesystem;
using pcl_smac_test::runTool;

namespace {
const std::string kTool = std::string(PCL_SMAC_TOOLS_DIR) + "/smac_swap_channels";
}

TEST(SmacSwapChannels, ScoresTheBaselineAndEachSwap) {
  if (!fs::exists(kTool)) GTEST_SKIP() << "smac_swap_channels is not built in this tree";
  PCL_SMAC_REQUIRE_SHARED(kitti, "semantickitti");
  const auto r = runTool(kTool, {"--real", kitti, "--max-frames", "1", "--sim-scans", "1", "--swaps",
                                 "remission-constant,elevation-own"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // mIoU, PQ, PQ-things, six class IoUs, frames swapped.
  const std::string row = R"( [01]\.\d{3} \| [01]\.\d{3} \| [01]\.\d{3} \|( [01]\.\d{3} \|){6} 1 / 1 \|)";
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(\| none \|)" + row))) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(\| remission-constant \|)" + row))) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(\| elevation-own \|)" + row))) << r.output;
  EXPECT_NE(r.output.find("1 labelled real frames"), std::string::npos) << r.output;
}

TEST(SmacSwapChannels, RefusesAnUnknownSwapAndMissingRoots) {
  if (!fs::exists(kTool)) GTEST_SKIP() << "smac_swap_channels is not built in this tree";
  auto r = runTool(kTool, {"--real", "/no/such/root"});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("/no/such/root"), std::string::npos) << r.output;
  r = runTool(kTool, {});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  PCL_SMAC_REQUIRE_SHARED(kitti, "semantickitti");
  r = runTool(kTool, {"--real", kitti, "--max-frames", "1", "--sim-scans", "1", "--swaps", "remission-sideways"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("unknown swap 'remission-sideways'"), std::string::npos) << r.output;
}
