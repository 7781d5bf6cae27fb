// Text forms of panoptic results: PyYAML float style, scores.txt keys, JSON, tables.
#include <gtest/gtest.h>

#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/eval/panoptic_report.h"

using namespace pcl_smac;

namespace {

TEST(PanopticReport, FloatsAreWrittenAsPyYamlDumpsThem) {
  EXPECT_EQ(pyyamlFloat(0.47916666666666663), "0.47916666666666663");
  EXPECT_EQ(pyyamlFloat(0.5520833333333333), "0.5520833333333333");
  EXPECT_EQ(pyyamlFloat(2.0 / 3.0), "0.6666666666666666");
  EXPECT_EQ(pyyamlFloat(0.5), "0.5");
  EXPECT_EQ(pyyamlFloat(1.0), "1.0");
  EXPECT_EQ(pyyamlFloat(0.0), "0.0");
  EXPECT_EQ(pyyamlFloat(0.1), "0.1");
  EXPECT_EQ(pyyamlFloat(0.0001), "0.0001");
  EXPECT_EQ(pyyamlFloat(0.00012), "0.00012");
  EXPECT_EQ(pyyamlFloat(1e-05), "1.0e-05");
  EXPECT_EQ(pyyamlFloat(1.5e-07), "1.5e-07");
  EXPECT_EQ(pyyamlFloat(123.25), "123.25");
  EXPECT_EQ(pyyamlFloat(1e16), "1.0e+16");
  EXPECT_EQ(pyyamlFloat(1234567890123456.0), "1234567890123456.0");
  EXPECT_EQ(pyyamlFloat(-0.25), "-0.25");
}

PanopticResults sample() {
  PanopticResults r;
  r.pq = 0.25;
  r.pq_dagger = 0.5;
  r.sq = 0.75;
  r.rq = 1.0 / 3.0;
  r.miou = 0.125;
  r.pq_things = 0.1;
  r.rq_things = 0.2;
  r.sq_things = 0.3;
  r.pq_stuff = 0.4;
  r.rq_stuff = 0.6;
  r.sq_stuff = 0.7;
  r.scans = 3;
  r.points = 300;
  r.min_points = 50;
  ClassScores car;
  car.train_id = 1;
  car.name = "car";
  car.is_thing = true;
  car.pq = 0.5;
  car.tp = 2;
  car.fp = 1;
  car.fn = 3;
  r.classes.push_back(car);
  return r;
}

TEST(PanopticReport, ScoresTxtHasTheReferenceKeysInPyYamlOrder) {
  EXPECT_EQ(scoresYaml(sample()),
            "iou_mean: 0.125\n"
            "pq_dagger: 0.5\n"
            "pq_mean: 0.25\n"
            "pq_stuff: 0.4\n"
            "pq_things: 0.1\n"
            "rq_mean: 0.3333333333333333\n"
            "rq_stuff: 0.6\n"
            "rq_things: 0.2\n"
            "sq_mean: 0.75\n"
            "sq_stuff: 0.7\n"
            "sq_things: 0.3\n");
}

TEST(PanopticReport, JsonCarriesMeansCountsAndClasses) {
  const std::string j = resultsJson(sample());
  for (const char* key : {"\"pq_mean\": 0.25", "\"pq_dagger\": 0.5", "\"iou_mean\": 0.125", "\"scans\": 3",
                          "\"min_points\": 50", "\"name\": \"car\"", "\"kind\": \"thing\"", "\"tp\": 2",
                          "\"fp\": 1", "\"fn\": 3"})
    EXPECT_NE(j.find(key), std::string::npos) << key << "\n" << j;
  EXPECT_EQ(j.front(), '{');
  EXPECT_EQ(j[j.size() - 2], '}');
}

TEST(PanopticReport, TablesShowPercent) {
  const std::string summary = formatSummaryTable(sample());
  EXPECT_NE(summary.find("PQ_Th"), std::string::npos);
  EXPECT_NE(summary.find("25.0"), std::string::npos);   // PQ
  EXPECT_NE(summary.find("33.3"), std::string::npos);   // RQ
  EXPECT_NE(summary.find("12.5"), std::string::npos);   // mIoU
  const std::string classes = formatClassTable(sample());
  EXPECT_NE(classes.find("car"), std::string::npos);
  EXPECT_NE(classes.find("thing"), std::string::npos);
  EXPECT_NE(classes.find("50.0"), std::string::npos);
}

}  // namespace
