// The facade on the bundled simulated scan (data/samples/sim_hdl64.bin/.label) against
// stored expected scores: with the ground truth as semantics (the instance step and the
// back-projection alone, always), and with the shipped model when one is installed.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <map>

#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/core/eval/panoptic_evaluator.h"
#include "pcl_smac/core/pipeline/oracle_backend.h"
#include "pcl_smac/core/pipeline/panoptic_pipeline.h"
#include "pcl_smac/facade_support.h"
#include "pcl_smac/smac_panoptic_segmentation.h"

namespace {

const std::string kScan = std::string(PCL_SMAC_SOURCE_DIR) + "/data/samples/sim_hdl64.bin";
const std::string kLabels = std::string(PCL_SMAC_SOURCE_DIR) + "/data/samples/sim_hdl64.label";

pcl_smac::PanopticResults score(pcl::SMACPanopticSegmentation<pcl::PointXYZI>& seg, const pcl_smac::Cloud::Ptr& cloud,
                                const std::vector<std::uint32_t>& truth) {
  seg.setInputCloud(cloud);
  pcl::PointCloud<pcl::PointXYZL> out;
  seg.segment(out);
  EXPECT_EQ(out.size(), cloud->size());
  pcl_smac::PanopticEvaluator eval(pcl_smac::ClassConfig::loadDefault());
  eval.addScan(pcl_smac::labelsOf(out), truth);
  return eval.results();
}

}  // namespace

// Stored from `smac_segment data/samples/sim_hdl64.bin OUT.pcd --labels data/samples/sim_hdl64.label --oracle`
// (default parameters: SMAC, cell 0.5 m, K 7 but 0 for bicycles, the per-class BFS radii of
// InstanceParams::defaultBfsRadiusByClass, KNN vote over every point; with the KNN vote for the
// lost points only it was PQ 0.640791, PQ-things 0.356989, mIoU 0.664029: under ground-truth
// semantics the pixel winners' labels are exact and the vote can only blur them; with one
// radius of 0.75 m for every class and the lost-points vote, PQ 0.623827, PQ-things 0.316699).
TEST(BundledScan, OracleSemanticsGiveTheStoredScores) {
  pcl_smac::Cloud::Ptr cloud(new pcl_smac::Cloud);
  pcl_smac::readBin(kScan, *cloud);
  const auto truth = pcl_smac::readLabels(kLabels, static_cast<long long>(cloud->size()));
  pcl::SMACPanopticSegmentation<pcl::PointXYZI> seg;
  seg.setSemanticBackend(std::make_shared<pcl_smac::GroundTruthOracleBackend>(
      *cloud, truth, pcl_smac::ClassConfig::loadDefault(), pcl_smac::SensorParams::hdl64()));
  const pcl_smac::PanopticResults r = score(seg, cloud, truth);
  std::printf("[ oracle ] PQ %.6f PQ-things %.6f PQ-stuff %.6f mIoU %.6f\n", r.pq, r.pq_things, r.pq_stuff, r.miou);
  EXPECT_NEAR(r.pq, 0.627445, 1e-5);
  EXPECT_NEAR(r.pq_things, 0.350864, 1e-5);
  EXPECT_NEAR(r.miou, 0.652318, 1e-5);
}

// The shipped model: the expected scores are stored next to the test data as
// tests/data/sim_hdl64_expected.txt ("<model file name> <PQ> <PQ-things> <mIoU>" per line).
TEST(BundledScan, ShippedModelGivesTheStoredScores) {
  const std::string model = pcl_smac::defaultModelPath();
  if (model.empty() || !pcl_smac::facadeHasNetwork()) GTEST_SKIP() << "no shipped model in data/models";
  const std::string model_name = model.substr(model.find_last_of('/') + 1);
  std::map<std::string, std::array<double, 3>> expected;
  std::ifstream in(std::string(PCL_SMAC_TEST_DATA) + "/sim_hdl64_expected.txt");
  std::string name;
  std::array<double, 3> v{};
  while (in >> name >> v[0] >> v[1] >> v[2]) expected[name] = v;
  pcl_smac::Cloud::Ptr cloud(new pcl_smac::Cloud);
  pcl_smac::readBin(kScan, *cloud);
  const auto truth = pcl_smac::readLabels(kLabels, static_cast<long long>(cloud->size()));
  pcl::SMACPanopticSegmentation<pcl::PointXYZI> seg;
  const pcl_smac::PanopticResults r = score(seg, cloud, truth);
  std::printf("[ %s ] PQ %.6f PQ-things %.6f mIoU %.6f\n", model_name.c_str(), r.pq, r.pq_things, r.miou);
  const auto it = expected.find(model_name);
  ASSERT_NE(it, expected.end())
      << "no stored scores for " << model_name << " in tests/data/sim_hdl64_expected.txt; measured PQ "
                 << r.pq << ", PQ-things " << r.pq_things << ", mIoU " << r.miou;
  EXPECT_NEAR(r.pq, it->second[0], 1e-4);
  EXPECT_NEAR(r.pq_things, it->second[1], 1e-4);
  EXPECT_NEAR(r.miou, it->second[2], 1e-4);
}
