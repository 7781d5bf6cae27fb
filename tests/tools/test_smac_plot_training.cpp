// smac_plot_training on a small log in smac_train's format: the SVG twin names the run,
// the axes and every series; the PNG has the chart's size; bad logs fail clearly.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "pcl_smac/core/eval/plot.h"
#include "pcl_smac/core/io/read_file.h"
#include "test_support.h"
#include "tools/png_header.h"
#include "tools/tool_runner.h"

using pcl_smac_test::runTool;
using pcl_smac_test::ScratchDir;

namespace {
const char* kHeader = "step,lr,total,wce,lovasz,tv,offset,repel,attract,val_pq,val_pq_things,val_pq_stuff,val_miou,seconds";

void writeLog(const std::string& path) {
  std::ofstream out(path);
  out << kHeader << "\n";
  for (int step = 10; step <= 300; step += 10) {
    const double t = 30.0 / step;
    out << step << ",0.01," << 4 * t << "," << t << "," << 0.5 * t << "," << 0.05 * t << "," << 0.2 * t << ","
        << 0.01 * t << "," << 0.02 * t << ",";
    if (step % 100 == 0) out << 0.001 * step << "," << 0.0008 * step << "," << 0.0012 * step << "," << 0.0015 * step;
    else out << ",,,";
    out << "," << step * 0.5 << "\n";
  }
}
}  // namespace

TEST(SmacPlotTraining, WritesPngAndSvgWithLabelsAndSeries) {
  ScratchDir dir;
  std::filesystem::create_directories(dir.path() / "myrun");
  const std::string log = (dir.path() / "myrun" / "log.csv").string();
  writeLog(log);
  const auto r = runTool("smac_plot_training", {log, dir.file("curves.png")});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(pcl_smac_test::pngSize(dir.file("curves.png")), std::make_pair(1000u, 60u + 3 * 380u));
  const std::vector<std::string> texts = pcl_smac::svgTexts(pcl_smac::readWholeFile(dir.file("curves.svg")));
  auto has = [&](const std::string& s) { return std::find(texts.begin(), texts.end(), s) != texts.end(); };
  EXPECT_TRUE(has("training run myrun (30 log rows)"));
  for (const std::string s : {"step", "loss (log scale)", "score (fraction)", "learning rate (log scale)", "total",
                              "weighted CE", "Lovasz", "TV", "offset", "repel", "attract", "PQ", "PQ-things",
                              "PQ-stuff", "mIoU", "learning rate"})
    EXPECT_TRUE(has(s)) << s;
}

TEST(SmacPlotTraining, RefusesLogsThatAreNotTrainingLogs) {
  ScratchDir dir;
  {
    std::ofstream(dir.file("bad.csv")) << "a,b,c\n1,2,3\n";
    std::ofstream(dir.file("short.csv")) << kHeader << "\n10,0.01,1\n";
  }
  auto r = runTool("smac_plot_training", {dir.file("bad.csv"), dir.file("o.png")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("bad.csv"), std::string::npos) << r.output;
  r = runTool("smac_plot_training", {dir.file("short.csv"), dir.file("o.png")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("columns"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("o.png")));
  r = runTool("smac_plot_training", {dir.file("missing.csv"), dir.file("o.png")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("missing.csv"), std::string::npos) << r.output;
}
