// Runs the built smac_evaluate: a good run on a small synthetic dataset (scores.txt keys
// and values derived by hand), the single-pair mode, threads, and the bad inputs of
// issue 3 (missing / extra predictions, wrong length, unknown raw ids, unreadable config).
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/core/class_config.h"
#include "test_support.h"
#include "tools/tool_runner.h"

using namespace pcl_smac;
using pcl_smac_test::runTool;
using pcl_smac_test::ScratchDir;

namespace fs = std::filesystem;

namespace {

constexpr int kPoints = 400;

// 400 points: 200 road (raw 40), 100 car instance 1, 100 car instance 2.
std::vector<std::uint32_t> groundTruth() {
  std::vector<std::uint32_t> l(200, 40);
  l.insert(l.end(), 100, encodePanoptic(10, 1));
  l.insert(l.end(), 100, encodePanoptic(10, 2));
  return l;
}

// The same, except that the second car's last 25 points are predicted road: car 2 has
// IoU 75/100, road 200/225 (panoptic and semantic alike), car semantic IoU 175/200.
std::vector<std::uint32_t> imperfectPrediction() {
  std::vector<std::uint32_t> l = groundTruth();
  for (int i = kPoints - 25; i < kPoints; ++i) l[i] = 40;
  return l;
}

class SmacEvaluate : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* name : {"000000", "000001", "000002"}) {
      writeLabels(gtPath(name), groundTruth());
      writeLabels(predPath(name), std::string(name) == "000001" ? imperfectPrediction() : groundTruth());
    }
  }
  std::string gtPath(const std::string& name) {
    fs::create_directories(dir_.path() / "data/sequences/08/labels");
    return dir_.file("data/sequences/08/labels/" + name + ".label");
  }
  std::string predPath(const std::string& name) {
    fs::create_directories(dir_.path() / "pred/sequences/08/predictions");
    return dir_.file("pred/sequences/08/predictions/" + name + ".label");
  }
  std::vector<std::string> datasetArgs(std::vector<std::string> more = {}) {
    std::vector<std::string> args = {"--dataset", dir_.file("data"), "--predictions", dir_.file("pred")};
    args.insert(args.end(), more.begin(), more.end());
    return args;
  }
  static std::map<std::string, double> readScores(const std::string& path) {
    std::map<std::string, double> out;
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
      const auto colon = line.find(": ");
      if (colon != std::string::npos) out[line.substr(0, colon)] = std::stod(line.substr(colon + 2));
    }
    return out;
  }
  ScratchDir dir_;
};

TEST_F(SmacEvaluate, GoodRunPrintsTablesAndWritesScoresWithTheReferenceKeys) {
  const auto r = runTool("smac_evaluate", datasetArgs({"--output", dir_.file("out")}));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("3 scans of sequences 08"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("PQ_Th"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("traffic-sign"), std::string::npos) << r.output;

  const auto scores = readScores(dir_.file("out/scores.txt"));
  const std::vector<std::string> keys = {"iou_mean",  "pq_dagger", "pq_mean",  "pq_stuff", "pq_things", "rq_mean",
                                         "rq_stuff", "rq_things", "sq_mean", "sq_stuff", "sq_things"};
  ASSERT_EQ(scores.size(), keys.size());
  for (const auto& k : keys) EXPECT_TRUE(scores.count(k)) << k;

  // By hand over the 3 scans: car 6 TP with IoU sum 5 + 0.75, road 3 TP with IoU sum
  // 2 + 200/225; car semantic IoU (200 + 200 + 175) / 600, road (600) / (600 + 25).
  const double car_sq = 5.75 / 6, road_sq = (2 + 200.0 / 225) / 3;
  const double car_iou = 575.0 / 600, road_iou = 600.0 / 625;
  EXPECT_NEAR(scores.at("pq_mean"), (car_sq + road_sq) / 19, 1e-15);
  EXPECT_NEAR(scores.at("pq_things"), car_sq / 8, 1e-15);
  EXPECT_NEAR(scores.at("pq_stuff"), road_sq / 11, 1e-15);
  EXPECT_NEAR(scores.at("rq_mean"), 2.0 / 19, 1e-15);
  EXPECT_NEAR(scores.at("iou_mean"), (car_iou + road_iou) / 19, 1e-15);
  EXPECT_NEAR(scores.at("pq_dagger"), (car_sq + road_iou) / 19, 1e-15);

  std::ifstream json(dir_.file("out/scores.json"));
  std::stringstream ss;
  ss << json.rdbuf();
  EXPECT_NE(ss.str().find("\"name\": \"car\""), std::string::npos);
  EXPECT_NE(ss.str().find("\"scans\": 3"), std::string::npos);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_.path() / "out"), fs::directory_iterator()), 2);  // no temporaries
}

TEST_F(SmacEvaluate, SplitSequencesAndThreadCountsGiveTheSameScores) {
  ASSERT_EQ(runTool("smac_evaluate", datasetArgs({"--split", "valid", "--output", dir_.file("a"), "--threads", "1"}))
                .exit_code,
            0);
  ASSERT_EQ(runTool("smac_evaluate", datasetArgs({"--sequences", "08", "--output", dir_.file("b"), "--threads", "3"}))
                .exit_code,
            0);
  // IoU sums add exactly, so the files are byte-identical whatever the thread count.
  std::ifstream a(dir_.file("a/scores.txt")), b(dir_.file("b/scores.txt"));
  std::stringstream sa, sb;
  sa << a.rdbuf();
  sb << b.rdbuf();
  EXPECT_EQ(sa.str(), sb.str());
  EXPECT_FALSE(sa.str().empty());
}

TEST_F(SmacEvaluate, SinglePairMode) {
  const auto r = runTool("smac_evaluate", {"--gt", gtPath("000001"), "--pred", predPath("000001"), "--output",
                                           dir_.file("one")});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto scores = readScores(dir_.file("one/scores.txt"));
  EXPECT_NEAR(scores.at("pq_things"), (1.75 / 2) / 8, 1e-15);
  EXPECT_NEAR(scores.at("pq_stuff"), (200.0 / 225) / 11, 1e-15);
}

TEST_F(SmacEvaluate, MissingPredictionIsNamed) {
  fs::remove(predPath("000001"));
  const auto r = runTool("smac_evaluate", datasetArgs({"--output", dir_.file("out")}));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("missing"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("000001.label"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_.file("out/scores.txt")));
}

TEST_F(SmacEvaluate, ExtraPredictionIsNamed) {
  writeLabels(predPath("000007"), groundTruth());
  const auto r = runTool("smac_evaluate", datasetArgs());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("extra"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("000007.label"), std::string::npos) << r.output;
}

TEST_F(SmacEvaluate, MissingPredictionDirectoryIsNamed) {
  fs::remove_all(dir_.path() / "pred/sequences/08");
  const auto r = runTool("smac_evaluate", datasetArgs());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("sequences/08/predictions"), std::string::npos) << r.output;
}

TEST_F(SmacEvaluate, WrongLengthIsNamed) {
  writeLabels(predPath("000002"), std::vector<std::uint32_t>(kPoints - 3, 40));
  for (const auto& args : {datasetArgs({"--threads", "2"}),
                           std::vector<std::string>{"--gt", gtPath("000002"), "--pred", predPath("000002")}}) {
    const auto r = runTool("smac_evaluate", args);
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.output.find("000002.label"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("397"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("400"), std::string::npos) << r.output;
  }
}

TEST_F(SmacEvaluate, UnknownRawIdIsAnErrorOrMappedToUnlabeledOnRequest) {
  std::vector<std::uint32_t> pred = groundTruth();
  pred[5] = encodePanoptic(400, 1);
  writeLabels(predPath("000000"), pred);
  const auto r = runTool("smac_evaluate", datasetArgs({"--output", dir_.file("out")}));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("000000.label"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("raw semantic id 400"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--map-unknown-to-unlabeled"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_.file("out/scores.txt")));

  const auto mapped = runTool("smac_evaluate", datasetArgs({"--map-unknown-to-unlabeled"}));
  EXPECT_EQ(mapped.exit_code, 0) << mapped.output;
}

TEST_F(SmacEvaluate, UnreadableOrMalformedConfigFails) {
  const auto r = runTool("smac_evaluate", datasetArgs({"--config", dir_.file("none.yaml")}));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("none.yaml"), std::string::npos) << r.output;
  std::ofstream(dir_.file("bad.yaml")) << "labels: [unclosed\n";
  const auto bad = runTool("smac_evaluate", datasetArgs({"--config", dir_.file("bad.yaml")}));
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.output.find("bad.yaml"), std::string::npos) << bad.output;
}

TEST_F(SmacEvaluate, UsageErrors) {
  const std::vector<std::vector<std::string>> cases = {
      {},
      {"--gt", gtPath("000000")},
      datasetArgs({"--split", "valid", "--sequences", "08"}),
      datasetArgs({"--split", "val"}),
      {"--gt", gtPath("000000"), "--pred", predPath("000000"), "--dataset", dir_.file("data")},
  };
  for (const auto& args : cases) {
    const auto r = runTool("smac_evaluate", args);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("usage"), std::string::npos) << r.output;
  }
  const auto not_dataset = runTool("smac_evaluate", {"--dataset", dir_.file("nowhere"), "--predictions", dir_.file("pred")});
  EXPECT_EQ(not_dataset.exit_code, 1);
  EXPECT_NE(not_dataset.output.find("nowhere"), std::string::npos) << not_dataset.output;
}

}  // namespace
