// Runs the built smac_adapt_prior with the shipped model: target scans that are the source
// scans themselves give no shift (offsets 0, recorded in the written model's notes, the
// input model untouched); a target without part of the source's classes gets offsets;
// missing or bad options, unlabelled source scans under --temperature fit and an output
// that is the input are refused with messages that name them.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include <gtest/gtest.h>

#include "pcl_smac/core/io/formats.h"
#include "test_support.h"
#include "tools/tool_runner.h"

namespace fs = std::filesystem;
using pcl_smac_test::runTool;
using pcl_smac_test::ScratchDir;

namespace {
const std::string kModel = std::string(PCL_SMAC_SOURCE_DIR) + "/data/models/default.smac";
const std::string kScan = std::string(PCL_SMAC_SOURCE_DIR) + "/data/samples/sim_hdl64.bin";
const std::string kLabels = std::string(PCL_SMAC_SOURCE_DIR) + "/data/samples/sim_hdl64.label";

// The offsets smac_model_info prints for a model (the prior_shift_offsets note).
std::vector<double> offsetsOf(const std::string& model) {
  const auto info = runTool("smac_model_info", {model});
  EXPECT_EQ(info.exit_code, 0) << info.output;
  const std::string key = "prior_shift_offsets: ";
  const auto at = info.output.find(key);
  if (at == std::string::npos) return {};
  std::istringstream line(info.output.substr(at + key.size(), info.output.find('\n', at) - at - key.size()));
  std::vector<double> out;
  for (double v; line >> v;) out.push_back(v);
  return out;
}

void labelledDataset(const std::string& root) {
  fs::create_directories(root + "/sequences/00/velodyne");
  fs::create_directories(root + "/sequences/00/labels");
  fs::copy_file(kScan, root + "/sequences/00/velodyne/000000.bin");
  fs::copy_file(kLabels, root + "/sequences/00/labels/000000.label");
}
}  // namespace

TEST(SmacAdaptPrior, NoShiftOnTheSourceItselfAndOffsetsWithoutTheGround) {
  for (const char* tool : {"smac_adapt_prior", "smac_model_info"})
    if (!fs::exists(pcl_smac_test::toolPath(tool))) GTEST_SKIP() << tool << " is not built";
  const ScratchDir dir;
  const std::string source = dir.file("source");
  labelledDataset(source);
  const std::string model_bytes = pcl_smac_test::fileBytes(kModel);

  const std::string same = dir.file("same.smac");
  auto r = runTool("smac_adapt_prior", {kModel, "--source", source, "--scans", source, "--out", same, "--threads", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("temperature"), std::string::npos) << r.output;
  const std::vector<double> none = offsetsOf(same);
  ASSERT_EQ(none.size(), 20u);
  for (double v : none) EXPECT_NEAR(v, 0.0, 1e-3);
  EXPECT_EQ(pcl_smac_test::fileBytes(kModel), model_bytes);

  // The target: the scan's points above the ground only (z > -1 m), so the ground classes
  // lose their share and the rest gain.
  pcl_smac::Cloud cloud;
  pcl_smac::readCloud(kScan, cloud);
  pcl_smac::Cloud upper;
  for (const auto& p : cloud.points)
    if (p.z > -1.0f) upper.push_back(p);
  ASSERT_GT(upper.size(), 1000u);
  ASSERT_LT(upper.size(), cloud.size() / 2);
  fs::create_directories(dir.file("upper"));
  pcl_smac::writeBin(dir.file("upper") + "/a.bin", upper);
  const std::string shifted = dir.file("shifted.smac");
  r = runTool("smac_adapt_prior", {kModel, "--source", source, "--scans", dir.file("upper"), "--out", shifted,
                                   "--temperature", "1", "--max-iterations", "1", "--threads", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<double> offsets = offsetsOf(shifted);
  ASSERT_EQ(offsets.size(), 20u);
  const int road = 9, building = 13;  // train ids of the SemanticKITTI learning map
  EXPECT_LT(offsets[road], -0.5) << r.output;
  EXPECT_GT(offsets[building], 0.3) << r.output;
}

TEST(SmacAdaptPrior, RefusesBadOptionsUnlabelledSourcesAndOverwritingItsInput) {
  if (!fs::exists(pcl_smac_test::toolPath("smac_adapt_prior"))) GTEST_SKIP() << "smac_adapt_prior is not built";
  const ScratchDir dir;
  const std::string source = dir.file("source");
  labelledDataset(source);
  const std::string plain = dir.file("plain");
  fs::create_directories(plain);
  fs::copy_file(kScan, plain + "/a.bin");

  auto r = runTool("smac_adapt_prior", {kModel, "--scans", plain, "--out", dir.file("o.smac")});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--source"), std::string::npos) << r.output;
  r = runTool("smac_adapt_prior", {kModel, "--source", source, "--scans", plain, "--out", dir.file("o.smac"),
                                   "--temperature", "hot"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("'hot'"), std::string::npos) << r.output;
  r = runTool("smac_adapt_prior", {kModel, "--source", source, "--scans", plain, "--out", dir.file("o.smac"),
                                   "--max-iterations", "0"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = runTool("smac_adapt_prior", {kModel, "--source", plain, "--scans", plain, "--out", dir.file("o.smac")});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("a.bin: has no .label file"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir.file("o.smac")));
  const std::string copy = dir.file("model.smac");
  fs::copy_file(kModel, copy);
  r = runTool("smac_adapt_prior", {copy, "--source", source, "--scans", plain, "--out", copy});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_EQ(pcl_smac_test::fileBytes(copy), pcl_smac_test::fileBytes(kModel));
}
