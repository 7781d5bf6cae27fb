#include <filesystem>

#include <gtest/gtest.h>

#include "pcl_smac/core/io/dataset.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/formats.h"
#include "test_support.h"

using namespace pcl_smac;

TEST(Dataset, ListsSequencesAndScansByName) {
  pcl_smac_test::ScratchDir dir;
  namespace fs = std::filesystem;
  for (const char* seq : {"08", "00"}) fs::create_directories(dir.path() / "sequences" / seq / "velodyne");
  fs::create_directories(dir.path() / "sequences" / "notes");
  Cloud one;
  one.push_back(pcl::PointXYZI(1.0f));
  for (const char* n : {"000002", "000000", "000001"}) writeBin((dir.path() / "sequences/08/velodyne" / (std::string(n) + ".bin")).string(), one);
  fs::create_directories(dir.path() / "sequences/08/labels");
  writeLabels((dir.path() / "sequences/08/labels/000001.label").string(), {10});
  const SemanticKittiDataset ds(dir.path().string());
  EXPECT_EQ(ds.sequences(), (std::vector<int>{0, 8}));
  EXPECT_EQ(ds.scanNames(8), (std::vector<std::string>{"000000", "000001", "000002"}));
  EXPECT_TRUE(ds.scanNames(0).empty());
  EXPECT_TRUE(ds.hasLabels(8, "000001"));
  EXPECT_FALSE(ds.hasLabels(8, "000000"));
  EXPECT_EQ(predictionPath("/p", 8, "000001"), "/p/sequences/08/predictions/000001.label");
}

TEST(Dataset, RootWithoutSequencesIsAnError) {
  pcl_smac_test::ScratchDir dir;
  EXPECT_THROW(SemanticKittiDataset(dir.path().string()), Error);
}

TEST(Dataset, SequenceListsParse) {
  EXPECT_EQ(parseSequenceList("00,08"), (std::vector<int>{0, 8}));
  EXPECT_EQ(parseSequenceList("0-3,9,2"), (std::vector<int>{0, 1, 2, 3, 9}));
  EXPECT_EQ(sequenceName(8), "08");
  EXPECT_EQ(sequenceName(21), "21");
  EXPECT_THROW(parseSequenceList("a,b"), Error);
  EXPECT_THROW(parseSequenceList(""), Error);
  EXPECT_THROW(parseSequenceList("5-2"), Error);
  EXPECT_THROW(parseSequenceList("99999999999"), Error);  // out of range: still our Error
  EXPECT_THROW(parseSequenceList("-3"), Error);
}

TEST(Dataset, ListsScanFilesInAllThreeLayouts) {
  namespace fs = std::filesystem;
  pcl_smac_test::ScratchDir dir;
  Cloud one;
  one.push_back(pcl::PointXYZI(1.0f));
  const fs::path kitti = dir.path() / "kitti", flat = dir.path() / "flat", plain = dir.path() / "plain";
  fs::create_directories(kitti / "sequences/03/velodyne");
  fs::create_directories(kitti / "sequences/03/labels");
  writeBin((kitti / "sequences/03/velodyne/000007.bin").string(), one);
  writeLabels((kitti / "sequences/03/labels/000007.label").string(), {10});
  fs::create_directories(flat / "velodyne");
  fs::create_directories(flat / "labels");
  writeBin((flat / "velodyne/000001.bin").string(), one);
  writeBin((flat / "velodyne/000000.bin").string(), one);
  writeLabels((flat / "labels/000000.label").string(), {40});
  fs::create_directories(plain);
  writeBin((plain / "b.bin").string(), one);
  writeBin((plain / "a.bin").string(), one);

  const auto k = listScanFiles(kitti.string());
  ASSERT_EQ(k.size(), 1u);
  EXPECT_EQ(k[0].id, "03/000007");
  EXPECT_EQ(k[0].labels, (kitti / "sequences/03/labels/000007.label").string());
  const auto f = listScanFiles(flat.string());
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0].id, "000000");
  EXPECT_FALSE(f[0].labels.empty());
  EXPECT_TRUE(f[1].labels.empty());  // 000001 has no label file
  const auto p = listScanFiles(plain.string());
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].id, "a");
  EXPECT_TRUE(p[0].labels.empty());

  fs::create_directories(dir.path() / "empty");
  EXPECT_THROW(listScanFiles((dir.path() / "empty").string()), Error);
  EXPECT_THROW(listScanFiles((dir.path() / "missing").string()), Error);
}
