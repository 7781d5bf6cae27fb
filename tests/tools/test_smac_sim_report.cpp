// Runs the built smac_sim_report on the real scans of ../shared/data (skipped when absent):
// the three layouts read at once, the range-image statistics of the real scans (which do
// not depend on the simulator), the realism checks and the range-image PNG.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>

#include <gtest/gtest.h>

#include "test_support.h"
#include "tools/tool_runner.h"

namespace fs = std::filesystem;
using pcl_smac_test::ScratchDir;
using pcl_smac_test::runTool;

TEST(SmacSimReport, RealScansOfThreeLayoutsNextToSimulatedOnes) {
  PCL_SMAC_REQUIRE_SHARED(kitti, "semantickitti");
  PCL_SMAC_REQUIRE_SHARED(flat, "segnet4d");
  PCL_SMAC_REQUIRE_SHARED(plain, "kitti_unlabeled");
  ScratchDir dir;
  const std::string png = dir.file("range.png"), report = dir.file("report.md");
  const auto r = runTool("smac_sim_report", {"--real", kitti, flat, plain, "--scans", "2", "--threads", "1", "--png", png,
                                             "--out", report});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // 3 + 4 labelled frames and 5 unlabelled scans; measured on these files (docs/simulator.md).
  EXPECT_NE(r.output.find("Scans: real 12 (7 labelled), simulated 2. Pixel fill: real 0.755"), std::string::npos)
      << r.output;
  // Every real scan splits into the HDL-64E's 64 lasers, the top one about 2.6 deg up and
  // spread over its sweep.
  EXPECT_NE(r.output.find("real 12 / 12"), std::string::npos) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(\| 0 \| \+2\.[5-7]\d \| 0\.[3-5]\d\d \|)"))) << r.output;
  // Real cars: about half the points return remission 0.
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(\| car \| 45556 \| \d+ \| [01]\.\d{3} \| 0\.553 \|)"))) << r.output;
  // One check line per threshold: 3 fill checks, all-point and 6 per-class TV distances,
  // and at least one zero-share line.
  const std::regex check_line(R"(\n(PASS|FAIL) )");
  const std::ptrdiff_t checks =
      std::distance(std::sregex_iterator(r.output.begin(), r.output.end(), check_line), std::sregex_iterator());
  EXPECT_GE(checks, 11) << r.output;
  EXPECT_NE(r.output.find("remission TV distance, terrain"), std::string::npos);
  // Remission by range: one row per 10 m bin, real / simulated, the last open-ended.
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(\| 0-10 \| [0-9]+ \| [0-9]+ \| 0\.[0-9]{3} / 0\.[0-9]{3} \|)")))
      << r.output;
  EXPECT_NE(r.output.find("| >= 50 |"), std::string::npos) << r.output;
  ASSERT_TRUE(fs::exists(png));
  EXPECT_GT(fs::file_size(png), 1000u);
  // The PNG's text twin: its title, both captions, the axes and the depth key.
  std::ifstream text(dir.file("range_text.txt"));
  const std::string texts(std::istreambuf_iterator<char>(text), {});
  for (const std::string t : {"range images projected on hdl64: a real scan above a simulated one",
                              "real: the first scan of --real", "simulated: hdl64, seed 1", "row (beam)", "depth [m]"})
    EXPECT_NE(texts.find(t + "\n"), std::string::npos) << t << " in\n" << texts;
  EXPECT_TRUE(fs::exists(report));
}

TEST(SmacSimReport, PngNeedsRealScans) {
  ScratchDir dir;
  const auto r = runTool("smac_sim_report", {"--scans", "1", "--threads", "1", "--png", dir.file("x.png")});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("--png needs real scans"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir.file("x.png")));
}
