// smac_infer's memory budget (issue 7): --batch N runs N scans through the network at
// once, --max-memory-mb shrinks the batch until its estimated peak fits, and a scan that
// alone does not fit is refused before any prediction is written. The model is a
// one-step smac_train run (VLP-16, width 4), the scans random.
#include <cmath>
#include <filesystem>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "pcl_smac/core/io/dataset.h"
#include "pcl_smac/core/io/formats.h"
#include "test_support.h"
#include "tools/tool_runner.h"

namespace fs = std::filesystem;
using pcl_smac_test::runTool;
using pcl_smac_test::ScratchDir;

namespace {

const std::string kTrain = pcl_smac_test::toolPath("smac_train");
const std::string kInfer = pcl_smac_test::toolPath("smac_infer");

void writeDataset(const std::string& root, int scans) {
  fs::create_directories(root + "/sequences/08/velodyne");
  fs::create_directories(root + "/sequences/08/labels");
  for (int k = 0; k < scans; ++k) {
    pcl_smac::Cloud c;
    std::vector<std::uint32_t> labels;
    for (int i = 0; i < 4000; ++i) {
      c.push_back(pcl_smac_test::polarPoint(3 + (i * 7 + k) % 40, (i * 0.37 + k) * 1.3, -14 + (i % 29)));
      labels.push_back(i % 4 ? 40u : 10u | (1u + i % 3) << 16);
    }
    char name[8];
    std::snprintf(name, sizeof name, "%06d", k);
    pcl_smac::writeBin(pcl_smac::sequenceFilePath(root, 8, "velodyne", name, ".bin"), c);
    pcl_smac::writeLabels(pcl_smac::sequenceFilePath(root, 8, "labels", name, ".label"), labels);
  }
}

double estimatedMbPerScan(const std::string& output) {
  std::smatch m;
  const std::regex re("estimated ([0-9.]+) MB per scan");
  return std::regex_search(output, m, re) ? std::stod(m[1]) : -1;
}

// A one-step VLP-16 model of width 4 in dir/model: its path, or "" (with a test failure) when
// smac_train fails.
std::string trainTinyModel(ScratchDir& dir) {
  const auto t = runTool(kTrain, {"--out", dir.file("model"), "--steps", "1", "--batch", "1", "--crop", "64",
                                  "--sensor", "vlp16", "--width", "4", "--threads", "1", "--val-scans", "0",
                                  "--warmup", "0", "--validate-every", "0"});
  EXPECT_EQ(t.exit_code, 0) << t.output;
  return t.exit_code == 0 ? dir.file("model/final.smac") : std::string();
}

std::size_t predictionCount(const std::string& root) {
  const std::string dir = root + "/sequences/08/predictions";
  if (!fs::exists(dir)) return 0;
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

}  // namespace

TEST(SmacInferMemory, BatchesShrinkToFitAndAScanThatCannotFitIsRefused) {
  if (!fs::exists(kTrain) || !fs::exists(kInfer)) GTEST_SKIP() << "smac_train or smac_infer is not built";
  ScratchDir dir;
  const std::string model = trainTinyModel(dir), data = dir.file("data");
  ASSERT_FALSE(model.empty());
  writeDataset(data, 3);
  const auto infer = [&](const std::string& out, const std::string& batch, const std::string& mb) {
    return runTool(kInfer, {"--dataset", data, "--output", dir.file(out), "--model", model, "--threads", "1",
                            "--workers", "1", "--batch", batch, "--max-memory-mb", mb});
  };

  const auto single = infer("pred1", "1", "0");
  ASSERT_EQ(single.exit_code, 0) << single.output;
  EXPECT_NE(single.output.find("batches of 1 scan(s)"), std::string::npos) << single.output;
  const double per_scan = estimatedMbPerScan(single.output);
  ASSERT_GT(per_scan, 2.0) << single.output;  // a VLP-16 image alone is 32768 pixels

  const auto all = infer("pred3", "3", "0");
  ASSERT_EQ(all.exit_code, 0) << all.output;
  EXPECT_NE(all.output.find("batches of 3 scan(s) (asked 3)"), std::string::npos) << all.output;
  // One forward pass over three scans labels them as three passes do.
  for (const std::string name : {"000000", "000001", "000002"}) {
    const auto a = pcl_smac::readLabels(pcl_smac::predictionPath(dir.file("pred1"), 8, name));
    const auto b = pcl_smac::readLabels(pcl_smac::predictionPath(dir.file("pred3"), 8, name));
    ASSERT_EQ(a.size(), 4000u);
    ASSERT_EQ(a.size(), b.size());
    std::size_t same = 0;
    for (std::size_t i = 0; i < a.size(); ++i) same += a[i] == b[i];
    EXPECT_GE(same, a.size() * 999 / 1000) << name;
  }

  // Room for two and a half scans: batches of two.
  const auto two = infer("pred2", "3", std::to_string(static_cast<long>(std::ceil(2.5 * per_scan))));
  ASSERT_EQ(two.exit_code, 0) << two.output;
  EXPECT_NE(two.output.find("batches of 2 scan(s) (asked 3)"), std::string::npos) << two.output;
  EXPECT_EQ(predictionCount(dir.file("pred2")), 3u);

  // Room for half a scan: refused, nothing written.
  const auto none = infer("pred0", "3", std::to_string(std::max(1L, static_cast<long>(per_scan / 2))));
  EXPECT_EQ(none.exit_code, 1) << none.output;
  EXPECT_NE(none.output.find("scan of 4000 points needs about"), std::string::npos) << none.output;
  EXPECT_NE(none.output.find("--max-memory-mb"), std::string::npos) << none.output;
  EXPECT_EQ(predictionCount(dir.file("pred0")), 0u);
}

// --workers 2 segments two scans at once, each worker with its own pipeline: the same
// labels as one worker; and the memory plan counts a batch per worker (room for one and a
// half scans: one worker).
TEST(SmacInferMemory, WorkersLabelAsOneWorkerDoesAndShareTheMemoryBudget) {
  if (!fs::exists(kTrain) || !fs::exists(kInfer)) GTEST_SKIP() << "smac_train or smac_infer is not built";
  ScratchDir dir;
  const std::string model = trainTinyModel(dir), data = dir.file("data");
  ASSERT_FALSE(model.empty());
  writeDataset(data, 4);
  const auto infer = [&](const std::string& out, const std::string& workers, const std::string& mb) {
    return runTool(kInfer, {"--dataset", data, "--output", dir.file(out), "--model", model, "--threads", "1",
                            "--workers", workers, "--max-memory-mb", mb});
  };
  const auto one = infer("pred1", "1", "0");
  ASSERT_EQ(one.exit_code, 0) << one.output;
  EXPECT_NE(one.output.find("1 worker(s), 1 thread(s) each"), std::string::npos) << one.output;
  const auto two = infer("pred2", "2", "0");
  ASSERT_EQ(two.exit_code, 0) << two.output;
  EXPECT_NE(two.output.find("2 worker(s), 1 thread(s) each"), std::string::npos) << two.output;
  EXPECT_NE(two.output.find("cores busy"), std::string::npos) << two.output;
  for (const std::string name : {"000000", "000001", "000002", "000003"})
    EXPECT_EQ(pcl_smac::readLabels(pcl_smac::predictionPath(dir.file("pred1"), 8, name)),
              pcl_smac::readLabels(pcl_smac::predictionPath(dir.file("pred2"), 8, name)))
        << name;
  const double per_scan = estimatedMbPerScan(one.output);
  ASSERT_GT(per_scan, 2.0) << one.output;
  const auto tight = infer("pred3", "2", std::to_string(static_cast<long>(std::ceil(1.5 * per_scan))));
  ASSERT_EQ(tight.exit_code, 0) << tight.output;
  EXPECT_NE(tight.output.find("1 worker(s)"), std::string::npos) << tight.output;
  EXPECT_EQ(predictionCount(dir.file("pred3")), 4u);
}
