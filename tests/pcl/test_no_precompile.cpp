// Other point types through the header-only path (PCL_NO_PRECOMPILE), as PCL users
// instantiate their own types: only PointXYZI and PointXYZ are precompiled in the facade
// library, so PointXYZINormal (x, y, z, intensity and more) and PointXYZRGB (x, y, z, no
// intensity) compile the template bodies here.
#define PCL_NO_PRECOMPILE
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include <pcl/common/io.h>

#include "facade_scene.h"
#include "pcl_smac/core/pipeline/oracle_backend.h"
#include "pcl_smac/smac_panoptic_segmentation.h"

namespace {

// Delegates to the ground-truth oracle and keeps the remission channel of the range image
// it was given, so a test can see what intensity the facade passed on.
class RecordingBackend : public pcl_smac::SemanticBackend {
 public:
  explicit RecordingBackend(std::shared_ptr<pcl_smac::SemanticBackend> inner) : inner_(std::move(inner)) {}
  std::string name() const override { return "recording " + inner_->name(); }
  pcl_smac::SensorParams sensor() const override { return inner_->sensor(); }
  pcl_smac::PixelPrediction predict(const pcl_smac::RangeImage& image) override {
    remission = image.remission;
    return inner_->predict(image);
  }
  std::vector<float> remission;

 private:
  std::shared_ptr<pcl_smac::SemanticBackend> inner_;
};

std::shared_ptr<RecordingBackend> recordingOracle(const facade_test::Scene& s) {
  return std::make_shared<RecordingBackend>(std::make_shared<pcl_smac::GroundTruthOracleBackend>(
      s.cloud, s.labels, pcl_smac::ClassConfig::loadDefault(), pcl_smac::SensorParams::hdl64()));
}

// The labels and instances the precompiled PointXYZI class gives on the scene.
pcl::PointCloud<pcl::PointXYZL> referenceLabels(const facade_test::Scene& s, std::vector<float>* remission) {
  const auto backend = recordingOracle(s);
  pcl::SMACPanopticSegmentation<pcl::PointXYZI> reference;
  reference.setInputCloud(s.cloud.makeShared());
  reference.setSemanticBackend(backend);
  pcl::PointCloud<pcl::PointXYZL> ref;
  reference.segment(ref);
  *remission = backend->remission;
  return ref;
}

template <typename PointT>
void expectSameAsXYZI(const facade_test::Scene& s, bool has_intensity) {
  std::vector<float> ref_remission;
  const pcl::PointCloud<pcl::PointXYZL> ref = referenceLabels(s, &ref_remission);
  ASSERT_EQ(ref.size(), s.cloud.size());

  typename pcl::PointCloud<PointT>::Ptr cloud(new pcl::PointCloud<PointT>);
  pcl::copyPointCloud(s.cloud, *cloud);
  const auto backend = recordingOracle(s);
  pcl::SMACPanopticSegmentation<PointT> seg;
  seg.setInputCloud(cloud);
  seg.setSemanticBackend(backend);
  pcl::PointCloud<pcl::PointXYZL> out;
  std::vector<pcl::PointIndices> instances;
  seg.segment(out, instances);
  ASSERT_EQ(out.size(), s.cloud.size());
  EXPECT_EQ(out.header.frame_id, s.cloud.header.frame_id);
  EXPECT_EQ(instances.size(), 3u);  // two cars and a person
  for (std::size_t i = 0; i < out.size(); ++i) {
    ASSERT_EQ(out[i].x, s.cloud[i].x) << i;
    ASSERT_EQ(out[i].label, ref[i].label) << i;
  }

  // The intensity reached the network input when the type has one, else it is 0.
  ASSERT_EQ(backend->remission.size(), ref_remission.size());
  std::size_t occupied = 0, nonzero = 0;
  for (std::size_t p = 0; p < ref_remission.size(); ++p) {
    if (ref_remission[p] < 0.0f) {
      EXPECT_LT(backend->remission[p], 0.0f) << "pixel " << p << " should be empty";
      continue;
    }
    ++occupied;
    nonzero += ref_remission[p] != 0.0f;
    if (has_intensity) ASSERT_EQ(backend->remission[p], ref_remission[p]) << "pixel " << p;
    else ASSERT_EQ(backend->remission[p], 0.0f) << "pixel " << p;
  }
  EXPECT_GT(occupied, 1000u);
  EXPECT_EQ(nonzero, occupied);  // the scene's intensities are all >= 0.1
}

}  // namespace

TEST(SMACPanopticSegmentationNoPrecompile, PointXYZINormalKeepsIntensityAndLabels) {
  expectSameAsXYZI<pcl::PointXYZINormal>(facade_test::smallScene(), true);
}

TEST(SMACPanopticSegmentationNoPrecompile, PointXYZRGBHasZeroIntensityAndTheSameLabels) {
  expectSameAsXYZI<pcl::PointXYZRGB>(facade_test::smallScene(), false);
}

TEST(SMACPanopticSegmentationNoPrecompile, IndicesWithAnotherPointType) {
  const facade_test::Scene s = facade_test::smallScene();
  pcl::PointCloud<pcl::PointXYZRGB>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZRGB>);
  pcl::copyPointCloud(s.cloud, *cloud);
  pcl::IndicesPtr idx(new pcl::Indices);
  for (int i = static_cast<int>(s.cloud.size()) - 1; i >= 0; i -= 2) idx->push_back(i);
  facade_test::Scene sub;
  for (const int i : *idx) {
    sub.cloud.push_back(s.cloud[i]);
    sub.labels.push_back(s.labels[i]);
  }
  pcl::SMACPanopticSegmentation<pcl::PointXYZRGB> seg;
  seg.setInputCloud(cloud);
  seg.setIndices(idx);
  seg.setSemanticBackend(recordingOracle(sub));
  pcl::PointCloud<pcl::PointXYZL> out;
  seg.filter(out);
  ASSERT_EQ(out.size(), idx->size());
  for (std::size_t k = 0; k < idx->size(); ++k) {
    ASSERT_EQ(out[k].x, s.cloud[(*idx)[k]].x) << k;
    EXPECT_EQ(pcl_smac::semanticOf(out[k].label), pcl_smac::semanticOf(sub.labels[k])) << k;
  }
}
