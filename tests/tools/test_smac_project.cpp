// Runs the built smac_project demo: a good run, and the bad inputs of the foundation issue.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "pcl_smac/core/io/formats.h"
#include "test_support.h"
#include "tools/png_header.h"
#include "tools/tool_runner.h"

using namespace pcl_smac;
using pcl_smac_test::ScratchDir;
using pcl_smac_test::runTool;

namespace {
Cloud smallScan() {
  Cloud c;
  for (int i = 0; i < 500; ++i) c.push_back(pcl_smac_test::polarPoint(5 + i % 40, i * 0.7, -20 + (i % 23)));
  return c;
}
}  // namespace

TEST(SmacProject, WritesAPngAndReportsCounts) {
  ScratchDir dir;
  writeBin(dir.file("s.bin"), smallScan());
  std::vector<std::uint32_t> labels(500, 40);
  writeLabels(dir.file("s.label"), labels);
  const auto r = runTool("smac_project", {dir.file("s.bin"), dir.file("s.png"), "--labels", dir.file("s.label")});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("500 points"), std::string::npos) << r.output;
  ASSERT_TRUE(std::filesystem::exists(dir.file("s.png")));
  // The figure: both 64 x 2048 images (rows drawn 4 pixels tall) and the key column beside them.
  const auto [width, height] = pcl_smac_test::pngSize(dir.file("s.png"));
  EXPECT_GT(width, 2048u + 250u);
  EXPECT_GT(height, 2u * 64u * 4u);
  // The figure's text twin and class key: every class of the scan with the count printed.
  std::ifstream text(dir.file("s_text.txt"));
  const std::string texts(std::istreambuf_iterator<char>(text), {});
  for (const std::string t : {"depth", "depth [m]", "row (beam)", "road 500"})
    EXPECT_NE(texts.find(t + "\n"), std::string::npos) << t << " in\n" << texts;
  std::ifstream key(dir.file("s_key.csv"));
  const std::string csv(std::istreambuf_iterator<char>(key), {});
  EXPECT_EQ(csv, "raw_id,class,r,g,b,points,instances,truth_points\n40,road,255,0,255,500,0,0\n");
  EXPECT_NE(r.output.find("road                 500"), std::string::npos) << r.output;
  EXPECT_EQ(dir.entryCount(), 5u);  // s.bin, s.label and the three outputs; no temporary left
}

TEST(SmacProject, BadInputsFailCleanly) {
  ScratchDir dir;
  writeBin(dir.file("s.bin"), smallScan());
  std::ofstream(dir.file("bad.bin"), std::ios::binary) << std::string(30, 'x');
  writeLabels(dir.file("short.label"), {1, 2, 3});
  const auto before = std::filesystem::file_size(dir.file("s.bin"));

  struct Case {
    std::vector<std::string> args;
    std::string expect;
  };
  const std::vector<Case> cases = {
      {{dir.file("missing.bin"), dir.file("o.png")}, "missing.bin"},
      {{dir.file("bad.bin"), dir.file("o.png")}, "multiple of 16"},
      {{dir.file("s.bin"), dir.file("o.png"), "--labels", dir.file("short.label")}, "3 labels"},
      {{dir.file("s.bin"), dir.file("o.png"), "--sensor", "hdl65"}, "unknown sensor"},
      {{dir.file("s.bin"), dir.file("s.bin")}, "overwrite"},
      {{dir.file("s.bin"), "/nonexistent/dir/o.png"}, "/nonexistent/dir/o.png"},
      {{dir.file("s.bin"), dir.file("o.png"), "--config", dir.file("none.yaml")}, "none.yaml"},
      {{"--bogus-option"}, "usage"},
  };
  for (const auto& c : cases) {
    std::vector<std::string> args = c.args;
    if (c.expect == "none.yaml") args.insert(args.end(), {"--labels", dir.file("s.label")});
    const auto r = runTool("smac_project", args);
    EXPECT_NE(r.exit_code, 0) << c.expect;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir.file("o.png"))) << c.expect;
  }
  EXPECT_EQ(std::filesystem::file_size(dir.file("s.bin")), before);
}
