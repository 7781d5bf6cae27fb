#include <gtest/gtest.h>

#include <sys/resource.h>

#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>

#include <pcl/common/io.h>

#include "facade_scene.h"
#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/core/pipeline/oracle_backend.h"
#include "pcl_smac/core/pipeline/panoptic_pipeline.h"
#include "pcl_smac/smac_panoptic_segmentation.h"

using facade_test::Scene;
using facade_test::smallScene;
using Seg = pcl::SMACPanopticSegmentation<pcl::PointXYZI>;

namespace {

std::shared_ptr<pcl_smac::GroundTruthOracleBackend> oracle(const pcl_smac::Cloud& cloud,
                                                           const std::vector<std::uint32_t>& labels,
                                                           pcl_smac::SensorParams sensor = pcl_smac::SensorParams::hdl64()) {
  return std::make_shared<pcl_smac::GroundTruthOracleBackend>(cloud, labels, pcl_smac::ClassConfig::loadDefault(),
                                                              sensor);
}

Seg::Ptr segmenterFor(const Scene& s) {
  Seg::Ptr seg(new Seg);
  seg->setInputCloud(s.cloud.makeShared());
  seg->setSemanticBackend(oracle(s.cloud, s.labels));
  return seg;
}

}  // namespace

TEST(SMACPanopticSegmentation, DefaultsAreThePapers) {
  const Seg seg;
  EXPECT_FLOAT_EQ(seg.getCellSize(), 0.5f);
  EXPECT_EQ(seg.getKernelSize(), 7);
  EXPECT_FLOAT_EQ(seg.getBfsRadius(), 0.75f);
  // Not the paper's (it gives no radius): one per thing class, chosen on validation scans.
  EXPECT_EQ(seg.getBfsRadiusByClass(), pcl_smac::InstanceParams::defaultBfsRadiusByClass());
  EXPECT_EQ(seg.getBfsRadiusByClass().size(), 8u);
  EXPECT_FLOAT_EQ(seg.getBfsRadiusByClass().at("person"), 0.3f);
  // Not the paper's either: bicycles keep their cell means (no SMA), chosen on validation scans.
  EXPECT_EQ(seg.getKernelSizeByClass(), (std::map<std::string, int>{{"bicycle", 0}}));
  EXPECT_EQ(seg.getInstanceBackend(), "smac");
  EXPECT_EQ(seg.getMinPointsPerInstance(), 5u);
  EXPECT_TRUE(seg.getUseKnn());
  EXPECT_EQ(seg.getKnnParameters().k, 5);
  EXPECT_EQ(seg.getNumberOfThreads(), 0u);
  EXPECT_EQ(seg.getModelFile(), "");
  EXPECT_EQ(seg.getSensor().height, 64);
  EXPECT_FALSE(seg.getSemanticBackend());
}

TEST(SMACPanopticSegmentation, OrderCountHeaderAndLabels) {
  const Scene s = smallScene();
  Seg::Ptr seg = segmenterFor(s);
  pcl::PointCloud<pcl::PointXYZL> out;
  std::vector<pcl::PointIndices> instances;
  seg->segment(out, instances);
  ASSERT_EQ(out.size(), s.cloud.size());
  EXPECT_EQ(out.width, s.cloud.size());
  EXPECT_EQ(out.height, 1u);
  EXPECT_EQ(out.header.frame_id, "velodyne");
  EXPECT_EQ(out.header.stamp, 123456789u);
  for (std::size_t i = 0; i < out.size(); ++i) {
    ASSERT_EQ(out[i].x, s.cloud[i].x);
    ASSERT_EQ(out[i].y, s.cloud[i].y);
    ASSERT_EQ(out[i].z, s.cloud[i].z);
    EXPECT_EQ(pcl_smac::semanticOf(out[i].label), pcl_smac::semanticOf(s.labels[i]));
  }
  // Same labels as the core pipeline, and one PointIndices per instance.
  const pcl_smac::PanopticPipeline pipe(oracle(s.cloud, s.labels), pcl_smac::ClassConfig::loadDefault(),
                                        pcl_smac::PanopticParams());
  const auto direct = pipe.segment(s.cloud).labels;
  for (std::size_t i = 0; i < out.size(); ++i) ASSERT_EQ(out[i].label, direct[i]);
  ASSERT_EQ(instances.size(), 3u);
  std::size_t total = 0;
  for (std::size_t k = 0; k < instances.size(); ++k) {
    EXPECT_EQ(instances[k].header.frame_id, "velodyne");
    for (const int idx : instances[k].indices) EXPECT_EQ(pcl_smac::instanceOf(out[idx].label), k + 1);
    total += instances[k].indices.size();
  }
  std::size_t thing_points = 0;
  for (const auto l : s.labels) thing_points += pcl_smac::instanceOf(l) > 0;
  EXPECT_EQ(total, thing_points);
  // filter() is segment().
  pcl::PointCloud<pcl::PointXYZL> filtered;
  seg->filter(filtered);
  ASSERT_EQ(filtered.size(), out.size());
  for (std::size_t i = 0; i < out.size(); ++i) ASSERT_EQ(filtered[i].label, out[i].label);
  EXPECT_EQ(seg->getLastResult().instance_count, 3u);
}

TEST(SMACPanopticSegmentation, IndicesSelectAndKeepOrder) {
  const Scene s = smallScene();
  // Every third point, in reverse order: output follows the indices.
  pcl::IndicesPtr idx(new pcl::Indices);
  for (int i = static_cast<int>(s.cloud.size()) - 1; i >= 0; i -= 3) idx->push_back(i);
  pcl_smac::Cloud sub;
  std::vector<std::uint32_t> sub_labels;
  for (const int i : *idx) {
    sub.push_back(s.cloud[i]);
    sub_labels.push_back(s.labels[i]);
  }
  Seg seg;
  seg.setInputCloud(s.cloud.makeShared());
  seg.setIndices(idx);
  seg.setSemanticBackend(oracle(sub, sub_labels));  // the oracle knows the indexed points
  pcl::PointCloud<pcl::PointXYZL> out;
  std::vector<pcl::PointIndices> instances;
  seg.segment(out, instances);
  ASSERT_EQ(out.size(), idx->size());
  EXPECT_EQ(out.height, 1u);
  for (std::size_t k = 0; k < idx->size(); ++k) {
    ASSERT_EQ(out[k].x, s.cloud[(*idx)[k]].x);
    EXPECT_EQ(pcl_smac::semanticOf(out[k].label), pcl_smac::semanticOf(sub_labels[k]));
  }
  ASSERT_EQ(instances.size(), 3u);
  std::set<int> chosen(idx->begin(), idx->end());
  for (const auto& inst : instances)
    for (const int i : inst.indices) {
      EXPECT_TRUE(chosen.count(i)) << "instance index " << i << " is not among the input indices";
      EXPECT_GT(pcl_smac::instanceOf(s.labels[i]), 0u);
    }
}

TEST(SMACPanopticSegmentation, NanPointsGetLabelZero) {
  Scene s = smallScene();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i : {0u, 10u, 700u}) s.cloud[i].x = nan;
  Seg::Ptr seg = segmenterFor(s);
  pcl::PointCloud<pcl::PointXYZL> out;
  seg->segment(out);
  ASSERT_EQ(out.size(), s.cloud.size());
  for (std::size_t i : {0u, 10u, 700u}) {
    EXPECT_EQ(out[i].label, 0u);
    EXPECT_TRUE(std::isnan(out[i].x));
  }
  EXPECT_FALSE(out.is_dense);
  EXPECT_EQ(pcl_smac::semanticOf(out[1].label), 40u);
}

TEST(SMACPanopticSegmentation, EmptyCloudAndOnePoint) {
  Seg seg;
  pcl_smac::Cloud::Ptr empty(new pcl_smac::Cloud);
  empty->header.frame_id = "e";
  seg.setInputCloud(empty);
  seg.setModelFile("/nonexistent/model.smac");  // not needed for an empty cloud
  pcl::PointCloud<pcl::PointXYZL> out;
  out.resize(4);
  seg.segment(out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(out.header.frame_id, "e");

  pcl_smac::Cloud::Ptr one(new pcl_smac::Cloud);
  one->push_back(pcl_smac_test::polarPoint(10.0, 20.0, -5.0));
  Seg seg1;
  seg1.setInputCloud(one);
  seg1.setSemanticBackend(oracle(*one, {pcl_smac::encodePanoptic(10, 4)}));
  seg1.segment(out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(pcl_smac::semanticOf(out[0].label), 10u);
  EXPECT_EQ(pcl_smac::instanceOf(out[0].label), 0u);  // 1 point < 5 points per instance
  seg1.setMinPointsPerInstance(1);
  seg1.segment(out);
  EXPECT_EQ(out[0].label, pcl_smac::encodePanoptic(10, 1));
}

TEST(SMACPanopticSegmentation, ErrorsGiveAnEmptyOutput) {
  Seg seg;
  pcl::PointCloud<pcl::PointXYZL> out;
  out.resize(3);
  seg.segment(out);  // no input: PCL_ERROR from initCompute
  EXPECT_TRUE(out.empty());
  const Scene s = smallScene();
  seg.setInputCloud(s.cloud.makeShared());
  seg.setModelFile("/nonexistent/model.smac");
  seg.segment(out);
  EXPECT_TRUE(out.empty());
  seg.setSemanticBackend(oracle(s.cloud, s.labels));
  seg.setInstanceBackend("nope");
  seg.segment(out);
  EXPECT_TRUE(out.empty());
  seg.setInstanceBackend("smac");
  seg.setBfsRadiusByClass({{"bus", 1.0f}});  // not a class of the table
  seg.segment(out);
  EXPECT_TRUE(out.empty());
  seg.setBfsRadius(0.75f);  // one radius for every class: clears the per-class ones
  EXPECT_TRUE(seg.getBfsRadiusByClass().empty());
  seg.segment(out);
  EXPECT_EQ(out.size(), s.cloud.size());
  seg.setKernelSizeByClass({{"road", 0}});  // not a thing class
  seg.segment(out);
  EXPECT_TRUE(out.empty());
  seg.setKernelSize(7);  // one K for every class: clears the per-class ones
  EXPECT_TRUE(seg.getKernelSizeByClass().empty());
  seg.segment(out);
  EXPECT_EQ(out.size(), s.cloud.size());
  seg.setInstanceBackend("hdbscan");
  seg.segment(out);
  EXPECT_EQ(out.size(), s.cloud.size());
  EXPECT_FALSE(seg.setSensor(std::string("hdl65")));
}

TEST(SMACPanopticSegmentation, EveryBackendThroughTheFacade) {
  const Scene s = smallScene();
  for (const std::string& name : pcl_smac::instanceBackendNames()) {
    Seg::Ptr seg = segmenterFor(s);
    seg->setInstanceBackend(name);
    pcl::PointCloud<pcl::PointXYZL> out;
    std::vector<pcl::PointIndices> instances;
    seg->segment(out, instances);
    EXPECT_EQ(instances.size(), 3u) << name;
  }
}

TEST(SMACPanopticSegmentation, PointXYZIsPrecompiledToo) {
  const Scene s = smallScene();
  pcl::PointCloud<pcl::PointXYZ>::Ptr xyz(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::copyPointCloud(s.cloud, *xyz);
  pcl::SMACPanopticSegmentation<pcl::PointXYZ> seg;
  seg.setInputCloud(xyz);
  seg.setSemanticBackend(oracle(s.cloud, s.labels));
  pcl::PointCloud<pcl::PointXYZL> out;
  seg.segment(out);
  ASSERT_EQ(out.size(), s.cloud.size());
  EXPECT_EQ(pcl_smac::semanticOf(out[800].label), pcl_smac::semanticOf(s.labels[800]));
}

TEST(SMACPanopticSegmentation, TwoMillionPoints) {
  // Two million points on a 64 x 2048 image (most lose their pixel): no crash, every
  // point labelled, and the peak memory stays bounded (< 2.5 GiB for the whole process).
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> az(-180.0f, 180.0f), el(-24.0f, 2.0f), r(3.0f, 60.0f);
  pcl_smac::Cloud::Ptr big(new pcl_smac::Cloud);
  big->reserve(2000000);
  std::vector<std::uint32_t> labels;
  labels.reserve(2000000);
  for (int i = 0; i < 2000000; ++i) {
    const float a = az(rng);
    big->push_back(pcl_smac_test::polarPoint(r(rng), a, el(rng)));
    // Cars in four azimuth sectors, road elsewhere.
    const int sector = static_cast<int>(std::floor((a + 180.0f) / 90.0f));
    labels.push_back(std::fabs(std::fmod(a + 180.0f, 90.0f) - 45.0f) < 2.0f
                         ? pcl_smac::encodePanoptic(10, static_cast<std::uint32_t>(sector + 1))
                         : 40u);
  }
  Seg seg;
  seg.setInputCloud(big);
  seg.setSemanticBackend(oracle(*big, labels));
  pcl::PointCloud<pcl::PointXYZL> out;
  seg.segment(out);
  ASSERT_EQ(out.size(), big->size());
  std::size_t road = 0;
  for (const auto& p : out.points) road += pcl_smac::semanticOf(p.label) == 40u;
  EXPECT_GT(road, 1000000u);
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  EXPECT_LT(ru.ru_maxrss / 1024, 2560) << "peak resident memory in MiB";
}

TEST(SMACPanopticSegmentation, OusterPcdWithExtraFieldsAndTheOs1Preset) {
  PCL_SMAC_REQUIRE_SHARED(pcd, "ouster128/000000.pcd");
  pcl_smac::Cloud::Ptr cloud(new pcl_smac::Cloud);
  pcl_smac::readPcd(pcd, *cloud);
  ASSERT_EQ(cloud->height, 128u);
  // Labels by a rule the test can predict point by point: road below the sensor, building above.
  std::vector<std::uint32_t> labels(cloud->size());
  for (std::size_t i = 0; i < cloud->size(); ++i) labels[i] = (*cloud)[i].z < -1.0f ? 40u : 50u;
  Seg seg;
  seg.setInputCloud(cloud);
  ASSERT_TRUE(seg.setSensor(std::string("os1-128")));
  EXPECT_EQ(seg.getSensor().height, 128);
  seg.setSemanticBackend(oracle(*cloud, labels, pcl_smac::SensorParams::os1_128()));
  seg.setUseKnn(false);
  pcl::PointCloud<pcl::PointXYZL> out;
  seg.segment(out);
  ASSERT_EQ(out.size(), cloud->size());
  EXPECT_EQ(out.width, cloud->width);  // organised input, organised output
  EXPECT_EQ(out.height, 128u);
  // Without KNN each point takes the class of its pixel's winner: for points that won
  // their pixel that is their own class.
  const pcl_smac::RangeImage img = pcl_smac::RangeProjection(pcl_smac::SensorParams::os1_128()).project(*cloud);
  std::size_t checked = 0, skipped = 0;
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    if (img.point_pixel[i] < 0) {
      EXPECT_EQ(out[i].label, 0u);
      ++skipped;
    } else if (img.pixel_point[img.point_pixel[i]] == static_cast<std::int32_t>(i)) {
      ASSERT_EQ(out[i].label, labels[i]) << i;
      ++checked;
    }
  }
  EXPECT_GT(checked, 50000u);
  EXPECT_GT(skipped, 0u);  // the Ouster scan has no-return points at the origin
}
