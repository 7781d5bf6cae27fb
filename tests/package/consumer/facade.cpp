// A downstream program on the facade with its own SemanticBackend (what a core-only
// package offers): every pixel is a car, offsets zero; a small box of points must come out
// as one car instance.
#include <cstdio>
#include <memory>

#include <pcl_smac/core/class_config.h>
#include <pcl_smac/core/pipeline/semantic_backend.h>
#include <pcl_smac/smac_panoptic_segmentation.h>

namespace {
class AllCars : public pcl_smac::SemanticBackend {
 public:
  explicit AllCars(int car) : car_(car) {}
  std::string name() const override { return "all cars"; }
  pcl_smac::SensorParams sensor() const override { return pcl_smac::SensorParams::hdl64(); }
  pcl_smac::PixelPrediction predict(const pcl_smac::RangeImage& image) override {
    pcl_smac::PixelPrediction p;
    p.height = image.height;
    p.width = image.width;
    p.num_classes = 20;
    p.semantic.assign(image.pixel_point.size(), 0);
    for (std::size_t i = 0; i < p.semantic.size(); ++i)
      if (image.pixel_point[i] >= 0) p.semantic[i] = car_;
    p.offset_xy.assign(p.semantic.size() * 2, 0.0f);
    return p;
  }

 private:
  int car_;
};
}  // namespace

int main() {
  const pcl_smac::ClassConfig config = pcl_smac::ClassConfig::loadDefault();
  pcl::PointCloud<pcl::PointXYZI>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZI>);
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 10; ++j) {
      pcl::PointXYZI p;
      p.x = 10.0f;
      p.y = -1.0f + 0.1f * i;
      p.z = -1.5f + 0.1f * j;
      p.intensity = 0.3f;
      cloud->push_back(p);
    }
  pcl::SMACPanopticSegmentation<pcl::PointXYZI> seg;
  seg.setSemanticBackend(std::make_shared<AllCars>(config.toTrain(10)));
  seg.setInputCloud(cloud);
  pcl::PointCloud<pcl::PointXYZL> labels;
  std::vector<pcl::PointIndices> instances;
  seg.segment(labels, instances);
  std::size_t cars = 0;
  for (const auto& l : labels.points) cars += (l.label & 0xFFFF) == 10;
  std::printf("points=%zu cars=%zu instances=%zu\n", labels.size(), cars, instances.size());
  return labels.size() == cloud->size() ? 0 : 1;
}
