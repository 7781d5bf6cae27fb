#include <fstream>

#include <gtest/gtest.h>

#include "pcl_smac/core/error.h"
#include "pcl_smac/core/class_config.h"
#include "test_support.h"

using namespace pcl_smac;

namespace {
ClassConfig bundled() { return ClassConfig::load(std::string(PCL_SMAC_SOURCE_DIR) + "/data/semantic-kitti.yaml"); }
}  // namespace

TEST(ClassConfig, ReadsTheOfficialTable) {
  const ClassConfig c = bundled();
  EXPECT_EQ(c.numClasses(), 20);
  EXPECT_EQ(c.thingIds(), (std::vector<int>{1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(c.stuffIds(), (std::vector<int>{9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19}));
  EXPECT_EQ(c.ignoredIds(), (std::vector<int>{0}));
  EXPECT_EQ(c.toTrain(10), 1);
  EXPECT_EQ(c.toTrain(252), 1);   // moving-car -> car
  EXPECT_EQ(c.toTrain(253), 7);   // moving-bicyclist -> bicyclist
  EXPECT_EQ(c.toTrain(258), 4);   // moving-truck -> truck
  EXPECT_EQ(c.toTrain(13), 5);    // bus -> other-vehicle
  EXPECT_EQ(c.toTrain(60), 9);    // lane-marking -> road
  EXPECT_EQ(c.toTrain(52), 0);    // other-structure -> unlabeled
  EXPECT_EQ(c.toTrain(99), 0);
  EXPECT_EQ(c.toTrain(1), 0);     // outlier
  EXPECT_EQ(c.toTrain(2), -1);    // not in the table
  EXPECT_EQ(c.toTrain(100000), -1);
  EXPECT_EQ(c.toRaw(1), 10u);
  EXPECT_EQ(c.toRaw(19), 81u);
  EXPECT_EQ(c.trainName(6), "person");
  EXPECT_TRUE(c.isThing(8));
  EXPECT_FALSE(c.isThing(9));
  EXPECT_TRUE(c.isStuff(9));
  EXPECT_TRUE(c.isIgnored(0));
  EXPECT_EQ(c.split("valid"), (std::vector<int>{8}));
  EXPECT_EQ(c.split("train").size(), 10u);
  EXPECT_THROW(c.split("nope"), Error);
}

TEST(ClassConfig, ColoursAreConvertedFromBgr) {
  const ClassConfig c = bundled();
  // color_map 10 (car) is [245, 150, 100] in BGR.
  EXPECT_EQ(c.rawColor(10), (Rgb{100, 150, 245}));
  EXPECT_EQ(c.trainColor(1), (Rgb{100, 150, 245}));
  EXPECT_EQ(c.rawColor(12345), (Rgb{0, 0, 0}));
}

TEST(ClassConfig, FrequenciesSumRawContentPerTrainId) {
  const ClassConfig c = bundled();
  const auto f = c.trainFrequencies();
  ASSERT_EQ(f.size(), 20u);
  // road = road (40) + lane-marking (60) content.
  EXPECT_NEAR(f[9], c.content().at(40) + c.content().at(60), 1e-15);
  double sum = 0;
  for (double v : f) sum += v;
  EXPECT_NEAR(sum, 1.0, 0.02);
}

TEST(ClassConfig, ThingsKeyOverridesTheReferenceNames) {
  const std::string yaml =
      "labels: {0: unlabeled, 1: a, 2: b}\n"
      "learning_map: {0: 0, 1: 1, 2: 2}\n"
      "learning_map_inv: {0: 0, 1: 1, 2: 2}\n"
      "learning_ignore: {0: true, 1: false, 2: false}\n"
      "things: [2]\n";
  const ClassConfig c = ClassConfig::parse(yaml, "inline");
  EXPECT_EQ(c.thingIds(), (std::vector<int>{2}));
  EXPECT_EQ(c.stuffIds(), (std::vector<int>{1}));
}

TEST(ClassConfig, MissingFileNamesIt) {
  try {
    ClassConfig::load("/nonexistent/dir/classes.yaml");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/classes.yaml"), std::string::npos);
  }
}

TEST(ClassConfig, MalformedYamlIsAnError) {
  pcl_smac_test::ScratchDir dir;
  const std::string path = dir.file("bad.yaml");
  std::ofstream(path) << "labels: {0: [unclosed\n";
  EXPECT_THROW(ClassConfig::load(path), Error);
  std::ofstream(path) << "labels: {0: x}\n";  // no learning_map
  try {
    ClassConfig::load(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("learning_map"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
}

TEST(ClassConfig, MissingInverseEntryIsAnError) {
  const std::string yaml =
      "labels: {0: u, 1: a}\nlearning_map: {0: 0, 1: 1}\nlearning_map_inv: {0: 0}\nlearning_ignore: {0: true}\n";
  EXPECT_THROW(ClassConfig::parse(yaml, "inline"), Error);
}

TEST(PanopticLabel, EncodesSemanticLowAndInstanceHigh) {
  const std::uint32_t l = encodePanoptic(252, 7);
  EXPECT_EQ(l, 252u | (7u << 16));
  EXPECT_EQ(semanticOf(l), 252u);
  EXPECT_EQ(instanceOf(l), 7u);
  EXPECT_EQ(instanceOf(encodePanoptic(10, 0xFFFF)), 0xFFFFu);
  EXPECT_EQ(semanticOf(encodePanoptic(0x1FFFF, 1)), 0xFFFFu);  // semantic is masked to 16 bits
}
