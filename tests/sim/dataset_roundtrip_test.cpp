// A simulated scan written in the SemanticKITTI layout reads back unchanged through the
// dataset reader, and the realism statistics count what was written.
#include <filesystem>

#include <gtest/gtest.h>

#include <unistd.h>

#include "pcl_smac/core/io/dataset.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/core/class_config.h"
#include "pcl_smac/sim/scan_statistics.h"
#include "pcl_smac/sim/simulator.h"

namespace fs = std::filesystem;

namespace pcl_smac::sim {
namespace {

TEST(SimulatedDataset, RoundTripThroughSemanticKittiReader) {
  const fs::path root = fs::temp_directory_path() / ("pcl_smac_sim_rt_" + std::to_string(::getpid()));
  fs::create_directories(root / "sequences" / "03" / "velodyne");
  fs::create_directories(root / "sequences" / "03" / "labels");
  const SimulatedScan scan = Simulator().scan(77);
  writeBin((root / "sequences/03/velodyne/000000.bin").string(), scan.cloud);
  writeLabels((root / "sequences/03/labels/000000.label").string(), scan.labels);

  const SemanticKittiDataset dataset(root.string());
  ASSERT_EQ(dataset.sequences(), std::vector<int>{3});
  ASSERT_EQ(dataset.scanNames(3), std::vector<std::string>{"000000"});
  ASSERT_TRUE(dataset.hasLabels(3, "000000"));
  Cloud cloud;
  readBin(dataset.scanPath(3, "000000"), cloud);
  const auto labels = readLabels(dataset.labelPath(3, "000000"), static_cast<long long>(cloud.size()));
  ASSERT_EQ(cloud.size(), scan.cloud.size());
  EXPECT_EQ(labels, scan.labels);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    ASSERT_EQ(cloud[i].x, scan.cloud[i].x);
    ASSERT_EQ(cloud[i].z, scan.cloud[i].z);
    ASSERT_EQ(cloud[i].intensity, scan.cloud[i].intensity);
  }
  EXPECT_EQ(fs::file_size(dataset.scanPath(3, "000000")), 16 * cloud.size());
  fs::remove_all(root);
}

TEST(ScanStatistics, CountsClassesThingsAndRanges) {
  const ClassConfig config = ClassConfig::loadDefault();
  Cloud cloud;
  std::vector<std::uint32_t> labels;
  auto add = [&](float x, std::uint32_t raw, std::uint32_t inst) {
    pcl::PointXYZI p;
    p.x = x;
    p.y = p.z = 0;
    p.intensity = 0.5f;
    cloud.push_back(p);
    labels.push_back(encodePanoptic(raw, inst));
  };
  add(5, 40, 0);
  add(15, 10, 1);
  add(16, 10, 1);
  add(25, 30, 2);
  add(200, 252, 1);  // another thing: same instance bits, other class
  ScanStatistics stats(10.0, 5);
  stats.add(cloud, labels, config);
  EXPECT_EQ(stats.scans(), 1u);
  EXPECT_EQ(stats.pointsPerScan()[0], 5u);
  EXPECT_EQ(stats.thingsPerScan()[0], 3u);
  EXPECT_EQ(stats.rangeHistogram(), (std::vector<std::size_t>{1, 2, 1, 0, 1}));
  EXPECT_EQ(stats.rawCounts().at(10), 2u);
  EXPECT_EQ(stats.trainCounts().at(1), 3u);  // car + moving-car
  EXPECT_DOUBLE_EQ(quantile(stats.thingPoints(), 1.0), 2.0);
  labels.pop_back();
  EXPECT_THROW(stats.add(cloud, labels, config), Error);
}

}  // namespace
}  // namespace pcl_smac::sim
