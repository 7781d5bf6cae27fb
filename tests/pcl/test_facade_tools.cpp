// The facade tools (smac_segment, smac_infer) on the bundled simulated scan, with the ground truth as semantics
// (the --oracle switch), so the tests do not depend on a trained model.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include "pcl_smac/core/io/dataset.h"
#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/io/read_file.h"
#include "test_support.h"
#ifndef PCL_SMAC_TOOLS_DIR
#define PCL_SMAC_TOOLS_DIR PCL_SMAC_BINARY_DIR "/tools"
#endif
#include "tools/png_header.h"
#include "tools/tool_runner.h"

using pcl_smac_test::runTool;
using pcl_smac_test::ScratchDir;

namespace {
const std::string kTools = std::string(PCL_SMAC_BINARY_DIR) + "/tools/";
const std::string kScan = std::string(PCL_SMAC_SOURCE_DIR) + "/data/samples/sim_hdl64.bin";
const std::string kLabels = std::string(PCL_SMAC_SOURCE_DIR) + "/data/samples/sim_hdl64.label";
}  // namespace

TEST(SmacSegment, WritesLabelsColouredPcdAndPng) {
  ScratchDir dir;
  const auto r = runTool(kTools + "smac_segment",
                         {kScan, dir.file("out.pcd"), "--labels", kLabels, "--oracle", "--color"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("car"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("time:"), std::string::npos);
  EXPECT_NE(r.output.find("PQ-things"), std::string::npos);

  pcl_smac::Cloud scan;
  pcl_smac::readBin(kScan, scan);
  const auto truth = pcl_smac::readLabels(kLabels);
  pcl::PointCloud<pcl::PointXYZL> labelled;
  ASSERT_EQ(pcl::io::loadPCDFile(dir.file("out.pcd"), labelled), 0);
  ASSERT_EQ(labelled.size(), scan.size());
  std::size_t same_class = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    ASSERT_EQ(labelled[i].x, scan[i].x);
    same_class += pcl_smac::semanticOf(labelled[i].label) == pcl_smac::semanticOf(truth[i]);
  }
  EXPECT_GT(same_class, scan.size() * 9 / 10);

  // The coloured cloud as pcl_viewer reads it: fields x y z rgb label, one point per point.
  pcl::PCLPointCloud2 blob;
  ASSERT_EQ(pcl::io::loadPCDFile(dir.file("out_color.pcd"), blob), 0);
  std::vector<std::string> fields;
  for (const auto& f : blob.fields) fields.push_back(f.name);
  // PointXYZRGBL stores its colour as "rgba", which pcl_viewer's RGB handler reads.
  EXPECT_EQ(fields, (std::vector<std::string>{"x", "y", "z", "rgba", "label"}));
  EXPECT_EQ(static_cast<std::size_t>(blob.width) * blob.height, scan.size());
  pcl::PointCloud<pcl::PointXYZRGBL> colored;
  ASSERT_EQ(pcl::io::loadPCDFile(dir.file("out_color.pcd"), colored), 0);
  std::size_t coloured = 0;
  for (std::size_t i = 0; i < colored.size(); ++i) {
    ASSERT_EQ(colored[i].label, labelled[i].label);
    coloured += (colored[i].r | colored[i].g | colored[i].b) != 0;
  }
  EXPECT_GT(coloured, scan.size() * 9 / 10);
  EXPECT_GT(std::filesystem::file_size(dir.file("out.png")), 10000u);
}

// The figure's key (OUT_key.csv, the twin of the key drawn in OUT.png) lists exactly the
// classes of the printed per-class table, with the same counts.
TEST(SmacSegment, FigureKeyMatchesThePrintedCounts) {
  ScratchDir dir;
  const auto r = runTool(kTools + "smac_segment", {kScan, dir.file("out.pcd"), "--labels", kLabels, "--oracle",
                                                      "--color", "--outlines"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::vector<std::string> printed;  // "name points instances truth" of the table
  std::istringstream out(r.output);
  std::string line;
  bool in_table = false;
  while (std::getline(out, line)) {
    if (line.rfind("  class ", 0) == 0) {
      in_table = true;
      continue;
    }
    if (!in_table) continue;
    if (line.rfind("  ", 0) != 0) break;
    std::istringstream cells(line);
    std::string name, points, instances, truth;
    cells >> name >> points >> instances >> truth;
    printed.push_back(name + " " + points + " " + instances + " " + truth);
  }
  std::vector<std::string> keyed;
  std::istringstream csv(pcl_smac::readWholeFile(dir.file("out_key.csv")));
  std::getline(csv, line);
  EXPECT_EQ(line, "raw_id,class,r,g,b,points,instances,truth_points");
  while (std::getline(csv, line)) {
    std::vector<std::string> c;
    std::stringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) c.push_back(cell);
    ASSERT_EQ(c.size(), 8u) << line;
    keyed.push_back(c[1] + " " + c[5] + " " + c[6] + " " + c[7]);
  }
  EXPECT_GE(keyed.size(), 5u);
  EXPECT_EQ(keyed, printed) << r.output;
  // Prediction, truth and errors (640 px each) beside the key, the range view below.
  const auto [w, h] = pcl_smac_test::pngSize(dir.file("out.png"));
  EXPECT_GE(w, 3u * (640 + 72) + 330);
  EXPECT_GE(h, 640u + 2 * 256);
}

TEST(SmacSegment, BadInputsFailClearly) {
  ScratchDir dir;
  auto r = runTool(kTools + "smac_segment", {dir.file("missing.bin"), dir.file("out.pcd")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("missing.bin"), std::string::npos) << r.output;
  r = runTool(kTools + "smac_segment", {kScan, kScan, "--labels", kLabels, "--oracle"});
  EXPECT_NE(r.exit_code, 0);  // never overwrite the input
  r = runTool(kTools + "smac_segment", {kScan, dir.file("o.pcd"), "--oracle"});
  EXPECT_EQ(r.exit_code, 2) << r.output;  // --oracle without --labels
  r = runTool(kTools + "smac_segment", {kScan, dir.file("o.pcd"), "--labels", kLabels, "--oracle", "--backend", "dbscan"});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("dbscan"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir.file("o.pcd")));
  r = runTool(kTools + "smac_segment", {kScan, dir.file("o.pcd"), "--model", dir.file("none.smac")});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("none.smac"), std::string::npos) << r.output;
}

// The input that crashed fuzz_panoptic_params (a complex key): a clean error naming the file.
TEST(SmacSegment, ParamsWithAComplexKeyFailNamingTheFile) {
  ScratchDir dir;
  const std::string crash =
      std::string(PCL_SMAC_SOURCE_DIR) + "/fuzz/regressions/fuzz_panoptic_params/refused_complex_key.yaml";
  const auto r = runTool(kTools + "smac_segment",
                         {kScan, dir.file("o.pcd"), "--labels", kLabels, "--oracle", "--params", crash});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("smac_segment: error: " + crash + ": a mapping as a key"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("o.pcd")));
}

TEST(SmacInfer, WritesEveryScanAndResumes) {
  ScratchDir dir;
  // A dataset of two copies of the bundled scan.
  pcl_smac::Cloud scan;
  pcl_smac::readBin(kScan, scan);
  const auto truth = pcl_smac::readLabels(kLabels);
  for (const std::string name : {"000000", "000001"}) {
    std::filesystem::create_directories(dir.file("data/sequences/08/velodyne"));
    std::filesystem::create_directories(dir.file("data/sequences/08/labels"));
    pcl_smac::writeBin(pcl_smac::sequenceFilePath(dir.file("data"), 8, "velodyne", name, ".bin"), scan);
    pcl_smac::writeLabels(pcl_smac::sequenceFilePath(dir.file("data"), 8, "labels", name, ".label"), truth);
  }
  auto r = runTool(kTools + "smac_infer", {"--dataset", dir.file("data"), "--output", dir.file("pred"), "--oracle"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("2 scans to segment"), std::string::npos) << r.output;
  const std::string first = pcl_smac::predictionPath(dir.file("pred"), 8, "000000");
  const auto pred = pcl_smac::readLabels(first, static_cast<long long>(scan.size()));
  // Resume: a removed prediction is redone, the other is kept as it is.
  std::filesystem::remove(pcl_smac::predictionPath(dir.file("pred"), 8, "000001"));
  const auto before = std::filesystem::last_write_time(first);
  r = runTool(kTools + "smac_infer", {"--dataset", dir.file("data"), "--output", dir.file("pred"), "--oracle"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("1 scans to segment, 1 already done"), std::string::npos) << r.output;
  EXPECT_EQ(std::filesystem::last_write_time(first), before);
  EXPECT_EQ(pcl_smac::readLabels(pcl_smac::predictionPath(dir.file("pred"), 8, "000001")), pred);
  // Nothing left behind under temporary names.
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.file("pred/sequences/08/predictions"))) files += e.is_regular_file();
  EXPECT_EQ(files, 2u);
  r = runTool(kTools + "smac_infer", {"--dataset", dir.file("nowhere"), "--output", dir.file("pred")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("nowhere"), std::string::npos);
}
