// Runs the built smac_simulate: the SemanticKITTI layout, determinism through the command
// line, resuming, drive mode, and the bad parameters of the simulator issue.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "pcl_smac/core/io/dataset.h"
#include "pcl_smac/core/io/formats.h"
#include "test_support.h"
#include "tools/tool_runner.h"

namespace fs = std::filesystem;
using namespace pcl_smac;
using pcl_smac_test::ScratchDir;
using pcl_smac_test::runTool;

namespace {

std::string bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t temporaries(const fs::path& root) {
  std::size_t n = 0;
  for (const auto& e : fs::recursive_directory_iterator(root)) n += e.path().filename().string().find(".tmp-") != std::string::npos;
  return n;
}

}  // namespace

TEST(SmacSimulate, WritesTheSemanticKittiLayoutAndResumes) {
  ScratchDir dir;
  const std::string out = dir.file("sim");
  const std::vector<std::string> args{"--out", out, "--sequences", "00,02", "--scans", "2", "--seed", "5", "--threads", "2"};
  auto r = runTool("smac_simulate", args);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const SemanticKittiDataset dataset(out);
  ASSERT_EQ(dataset.sequences(), (std::vector<int>{0, 2}));
  for (int seq : {0, 2}) {
    ASSERT_EQ(dataset.scanNames(seq), (std::vector<std::string>{"000000", "000001"}));
    for (const auto& name : dataset.scanNames(seq)) {
      Cloud cloud;
      readBin(dataset.scanPath(seq, name), cloud);
      EXPECT_GT(cloud.size(), 100000u);
      EXPECT_EQ(readLabels(dataset.labelPath(seq, name)).size(), cloud.size());
    }
  }
  EXPECT_NE(bytes(dataset.scanPath(0, "000000")), bytes(dataset.scanPath(2, "000000")));
  EXPECT_EQ(temporaries(out), 0u);

  // A lost scan is made again with the same bytes; complete scans are skipped.
  const std::string kept = bytes(dataset.scanPath(2, "000001"));
  const std::string label = bytes(dataset.labelPath(2, "000001"));
  fs::remove(dataset.scanPath(2, "000001"));
  r = runTool("smac_simulate", args);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("3 scans already complete"), std::string::npos) << r.output;
  EXPECT_EQ(bytes(dataset.scanPath(2, "000001")), kept);
  EXPECT_EQ(bytes(dataset.labelPath(2, "000001")), label);

  // Resuming with other settings would mix two datasets: refused, nothing written.
  r = runTool("smac_simulate", {"--out", out, "--sequences", "00", "--scans", "3", "--seed", "6"});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("other settings"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dataset.scanPath(0, "000002")));
}

TEST(SmacSimulate, DriveModeWritesPosesAndPcd) {
  ScratchDir dir;
  const std::string out = dir.file("drive");
  const auto r = runTool("smac_simulate", {"--out", out, "--sequences", "1", "--scans", "3", "--mode", "drive", "--pcd",
                                           "--sensor", "vlp16", "--threads", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream poses(out + "/sequences/01/poses.txt");
  std::string line;
  int lines = 0;
  while (std::getline(poses, line)) {
    std::istringstream in(line);
    double v;
    int n = 0;
    while (in >> v) ++n;
    EXPECT_EQ(n, 12);
    ++lines;
  }
  EXPECT_EQ(lines, 3);
  Cloud from_pcd, from_bin;
  readPcd(out + "/sequences/01/pcd/000002.pcd", from_pcd);
  readBin(out + "/sequences/01/velodyne/000002.bin", from_bin);
  ASSERT_EQ(from_pcd.size(), from_bin.size());
  EXPECT_EQ(from_pcd[10].x, from_bin[10].x);
}

TEST(SmacSimulate, BadParametersGiveClearErrors) {
  ScratchDir dir;
  auto r = runTool("smac_simulate", {"--out", dir.file("a"), "--scans", "1", "--sensor", "hdl65"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("unknown sensor 'hdl65'"), std::string::npos) << r.output;
  r = runTool("smac_simulate", {"--out", dir.file("a"), "--scans", "0"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--scans must be at least 1"), std::string::npos) << r.output;
  r = runTool("smac_simulate", {"--out", dir.file("a"), "--scans", "1", "--mode", "fly"});
  EXPECT_EQ(r.exit_code, 2);
  std::ofstream(dir.file("plain_file")) << "x";
  r = runTool("smac_simulate", {"--out", dir.file("plain_file") + "/sub", "--scans", "1"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("cannot create the output directory"), std::string::npos) << r.output;
  r = runTool("smac_simulate", {"--scans", "1"});
  EXPECT_EQ(r.exit_code, 2);
}

TEST(SmacSimulate, KilledRunLeavesOnlyWholeScansAndResumes) {
  ScratchDir dir;
  const std::string out = dir.file("killed");
  // 200 scans take ~6 s of one core (~30 ms each, docs/simulator.md): killed after 0.5 s the
  // run is cut well before its end on any machine this runs on.
  const std::vector<std::string> args{"--out", out, "--scans", "200", "--seed", "9", "--threads", "1"};
  const auto killed = runTool("smac_simulate", args, "timeout -s KILL 0.5");
  EXPECT_NE(killed.exit_code, 0) << "the run finished before it was killed; the test needs a longer run";
  // On a loaded machine the kill may come before the sequence's folder exists: no scan then.
  if (std::filesystem::exists(out + "/sequences/00/velodyne")) {
    const SemanticKittiDataset dataset(out);
    const auto done = dataset.scanNames(0);
    EXPECT_LT(done.size(), 200u);
    for (const auto& name : done) {  // every .bin under its final name is whole and has its labels
      Cloud cloud;
      readBin(dataset.scanPath(0, name), cloud);
      EXPECT_EQ(readLabels(dataset.labelPath(0, name)).size(), cloud.size()) << name;
    }
  }
  const auto r = runTool("smac_simulate", args);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(SemanticKittiDataset(out).scanNames(0).size(), 200u);
  EXPECT_EQ(temporaries(out), 0u);
}

TEST(SmacSimulate, ASceneFileSetsTheKnobsAndABadOneIsRefusedByName) {
  ScratchDir dir;
  const std::string scene = dir.file("empty_streets.yaml");
  std::ofstream(scene) << "thing_density: 0\n";
  const std::string out = dir.file("sim");
  auto r = runTool("smac_simulate", {"--out", out, "--scans", "1", "--seed", "5", "--threads", "1", "--scene", scene});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const SemanticKittiDataset dataset(out);
  const auto labels = readLabels(dataset.labelPath(0, "000000"));
  ASSERT_GT(labels.size(), 100000u);
  for (const std::uint32_t l : labels) ASSERT_EQ(l >> 16, 0u) << "a thing in a scene without things";
  EXPECT_NE(bytes(out + "/simulation.yaml").find("scene: " + scene), std::string::npos);

  const std::string typo = dir.file("typo.yaml");
  std::ofstream(typo) << "thing_densty: 0\n";
  const std::string out2 = dir.file("sim2");
  r = runTool("smac_simulate", {"--out", out2, "--scans", "1", "--scene", typo});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(typo + ": unknown scene knob 'thing_densty'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out2 + "/sequences/00/velodyne/000000.bin"));
}
