// Runs the built smac_pseudo_label with the shipped model on the bundled simulated scan, and
// smac_infer on the same scan: with no confidence floor the pseudo-labels are smac_infer's
// predictions; with a floor they are those predictions with some points unlabelled; a second
// run resumes; bad options and an output that is an input root are refused.
#include <filesystem>
#include <fstream>
#include <iterator>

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

}  // namespace

TEST(SmacPseudoLabel, KeepsThePredictionsAboveTheConfidenceFloor) {
  for (const char* tool : {"smac_pseudo_label", "smac_infer"})
    if (!fs::exists(pcl_smac_test::toolPath(tool))) GTEST_SKIP() << tool << " is not built";
  const ScratchDir dir;
  const std::string dataset = dir.file("dataset");
  fs::create_directories(dataset + "/sequences/00/velodyne");
  fs::copy_file(kScan, dataset + "/sequences/00/velodyne/000000.bin");

  const auto infer = runTool("smac_infer", {"--dataset", dataset, "--output", dir.file("pred"), "--model", kModel});
  ASSERT_EQ(infer.exit_code, 0) << infer.output;
  const auto predicted = pcl_smac::readLabels(dir.file("pred") + "/sequences/00/predictions/000000.label");

  const std::string all = dir.file("all");
  const auto r0 = runTool("smac_pseudo_label", {kModel, "--scans", dataset, "--out", all, "--min-confidence", "0"});
  ASSERT_EQ(r0.exit_code, 0) << r0.output;
  EXPECT_EQ(pcl_smac::readLabels(all + "/labels/000000.label"), predicted);
  EXPECT_EQ(pcl_smac_test::fileBytes(all + "/velodyne/000000.bin"), pcl_smac_test::fileBytes(kScan));
  EXPECT_NE(pcl_smac_test::fileBytes(all + "/sources.txt").find("sequences/00/velodyne/000000.bin"), std::string::npos);

  const std::string confident = dir.file("confident");
  const auto r1 = runTool("smac_pseudo_label", {kModel, "--scans", dataset, "--out", confident, "--min-confidence", "0.9"});
  ASSERT_EQ(r1.exit_code, 0) << r1.output;
  const auto kept = pcl_smac::readLabels(confident + "/labels/000000.label");
  ASSERT_EQ(kept.size(), predicted.size());
  std::size_t labelled = 0, unlabelled = 0;
  for (std::size_t i = 0; i < kept.size(); ++i) {
    if (kept[i] == 0) {
      unlabelled += (predicted[i] & 0xFFFFu) != 0;
      continue;
    }
    ASSERT_EQ(kept[i], predicted[i]) << "point " << i;
    ++labelled;
  }
  EXPECT_GT(labelled, kept.size() / 2);
  EXPECT_GT(unlabelled, 0u);

  // A second run finds the label file and keeps it.
  const auto again = runTool("smac_pseudo_label", {kModel, "--scans", dataset, "--out", confident, "--min-confidence", "0.5"});
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(pcl_smac::readLabels(confident + "/labels/000000.label"), kept);
}

TEST(SmacPseudoLabel, RefusesBadOptionsAndWritingIntoItsInput) {
  if (!fs::exists(pcl_smac_test::toolPath("smac_pseudo_label"))) GTEST_SKIP() << "smac_pseudo_label is not built";
  const ScratchDir dir;
  const std::string input = dir.file("scans");
  fs::create_directories(input);
  fs::copy_file(kScan, input + "/a.bin");
  auto r = runTool("smac_pseudo_label", {kModel, "--scans", input, "--out", input});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("must not be an input root"), std::string::npos) << r.output;
  r = runTool("smac_pseudo_label", {kModel, "--scans", input, "--out", dir.file("o"), "--min-confidence", "1.5"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = runTool("smac_pseudo_label", {kModel, "--scans", dir.file("none"), "--out", dir.file("o")});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(dir.file("none")), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir.file("o") + "/labels"));
}
