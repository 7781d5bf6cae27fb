#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>

#include "pcl_smac/core/io/dataset.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/core/class_config.h"
#include "test_support.h"

using namespace pcl_smac;
using pcl_smac_test::ScratchDir;
using pcl_smac_test::errorOf;

namespace {

Cloud sampleCloud(std::size_t n) {
  Cloud c;
  for (std::size_t i = 0; i < n; ++i) {
    pcl::PointXYZI p;
    p.x = 0.5f * i;
    p.y = -1.25f * i;
    p.z = 0.125f + i;
    p.intensity = 0.01f * (i % 100);
    c.push_back(p);
  }
  return c;
}

void expectSameXyzi(const Cloud& a, const Cloud& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].x, b[i].x);
    EXPECT_EQ(a[i].y, b[i].y);
    EXPECT_EQ(a[i].z, b[i].z);
    EXPECT_EQ(a[i].intensity, b[i].intensity);
  }
}


}  // namespace

TEST(BinFormat, RoundTrip) {
  ScratchDir dir;
  const Cloud c = sampleCloud(1000);
  writeBin(dir.file("a.bin"), c);
  EXPECT_EQ(std::filesystem::file_size(dir.file("a.bin")), 16000u);
  Cloud back;
  readBin(dir.file("a.bin"), back);
  expectSameXyzi(c, back);
  EXPECT_EQ(back.height, 1u);
  EXPECT_EQ(back.width, 1000u);
  EXPECT_EQ(dir.entryCount(), 1u);  // no temporary left behind
}

TEST(BinFormat, EmptyFileIsAnEmptyCloud) {
  ScratchDir dir;
  std::ofstream(dir.file("e.bin"), std::ios::binary);
  Cloud c = sampleCloud(3);
  readBin(dir.file("e.bin"), c);
  EXPECT_TRUE(c.empty());
}

TEST(BinFormat, SizeNotMultipleOf16IsAnErrorNamingTheFile) {
  ScratchDir dir;
  std::ofstream(dir.file("bad.bin"), std::ios::binary) << std::string(17, 'x');
  Cloud c;
  const std::string msg = errorOf([&] { readBin(dir.file("bad.bin"), c); });
  EXPECT_NE(msg.find(dir.file("bad.bin")), std::string::npos);
  EXPECT_NE(msg.find("multiple of 16"), std::string::npos);
}

TEST(BinFormat, MissingFileIsAnError) {
  Cloud c;
  const std::string msg = errorOf([&] { readBin("/nonexistent/x.bin", c); });
  EXPECT_NE(msg.find("/nonexistent/x.bin"), std::string::npos);
}

TEST(LabelFormat, RoundTripAndCloudConversion) {
  ScratchDir dir;
  const Cloud c = sampleCloud(5);
  const std::vector<std::uint32_t> labels{0, 10, (3u << 16) | 10u, 40, (7u << 16) | 252u};
  writeLabels(dir.file("a.label"), labels);
  EXPECT_EQ(readLabels(dir.file("a.label"), 5), labels);
  LabelCloud lc;
  toLabelCloud(c, labels, lc);
  ASSERT_EQ(lc.size(), 5u);
  EXPECT_EQ(lc[2].label, (3u << 16) | 10u);
  EXPECT_EQ(lc[4].x, c[4].x);
  EXPECT_EQ(labelsOf(lc), labels);
  EXPECT_THROW(toLabelCloud(c, {1, 2}, lc), Error);
}

TEST(LabelFormat, CountDifferentFromScanIsAnError) {
  ScratchDir dir;
  writeLabels(dir.file("a.label"), {1, 2, 3});
  const std::string msg = errorOf([&] { readLabels(dir.file("a.label"), 4); });
  EXPECT_NE(msg.find(dir.file("a.label")), std::string::npos);
  EXPECT_NE(msg.find("3 labels"), std::string::npos);
  EXPECT_NE(msg.find("4 points"), std::string::npos);
  std::ofstream(dir.file("odd.label"), std::ios::binary) << "abcde";
  EXPECT_THROW(readLabels(dir.file("odd.label")), Error);
}

TEST(LabelFormat, ReadingIntoAVectorReusesItAndReplacesItsContent) {
  ScratchDir dir;
  writeLabels(dir.file("long.label"), std::vector<std::uint32_t>(1000, 40));
  writeLabels(dir.file("short.label"), {7, 8});
  writeLabels(dir.file("empty.label"), {});
  std::vector<std::uint32_t> buffer;
  readLabels(dir.file("long.label"), buffer);
  ASSERT_EQ(buffer.size(), 1000u);
  const std::uint32_t* storage = buffer.data();
  readLabels(dir.file("short.label"), buffer);
  EXPECT_EQ(buffer, (std::vector<std::uint32_t>{7, 8}));
  EXPECT_EQ(buffer.data(), storage);  // no new allocation
  readLabels(dir.file("empty.label"), buffer);
  EXPECT_TRUE(buffer.empty());
  EXPECT_THROW(readLabels(dir.file("short.label"), buffer, 3), Error);
  EXPECT_THROW(readLabels(dir.file("none.label"), buffer), Error);
  EXPECT_THROW(readLabels(dir.path().string(), buffer), Error);
}

TEST(AtomicWrite, UnwritableDirectoryLeavesNothing) {
  const std::string msg = errorOf([] { writeLabels("/nonexistent/dir/a.label", {1}); });
  EXPECT_NE(msg.find("/nonexistent/dir/a.label"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists("/nonexistent/dir"));
}

TEST(AtomicWrite, ReplacesAnExistingFileCompletely) {
  ScratchDir dir;
  writeLabels(dir.file("a.label"), {1, 2, 3, 4});
  writeLabels(dir.file("a.label"), {9});
  EXPECT_EQ(readLabels(dir.file("a.label")), (std::vector<std::uint32_t>{9}));
  EXPECT_EQ(dir.entryCount(), 1u);
}

class PcdEncodingTest : public ::testing::TestWithParam<PcdEncoding> {};

TEST_P(PcdEncodingTest, RoundTrip) {
  ScratchDir dir;
  Cloud c = sampleCloud(257);
  writePcd(dir.file("a.pcd"), c, GetParam());
  Cloud back;
  readPcd(dir.file("a.pcd"), back);
  if (GetParam() == PcdEncoding::Ascii) {
    ASSERT_EQ(back.size(), c.size());
    for (std::size_t i = 0; i < c.size(); ++i) EXPECT_NEAR(back[i].x, c[i].x, 1e-5);
  } else {
    expectSameXyzi(c, back);
  }
  Cloud via_ext;
  readCloud(dir.file("a.pcd"), via_ext);
  EXPECT_EQ(via_ext.size(), c.size());
}

INSTANTIATE_TEST_SUITE_P(AllEncodings, PcdEncodingTest,
                         ::testing::Values(PcdEncoding::Ascii, PcdEncoding::Binary, PcdEncoding::BinaryCompressed));

TEST(PcdFormat, ExtraFieldsAreIgnoredAndOrganisationKept) {
  ScratchDir dir;
  pcl::PointCloud<pcl::PointXYZINormal> c;
  c.width = 3;
  c.height = 2;
  c.resize(6);
  for (int i = 0; i < 6; ++i) {
    c[i].x = i;
    c[i].y = 2.0f * i;
    c[i].z = -i;
    c[i].intensity = 0.1f * i;
    c[i].normal_x = 99.0f;
  }
  c.width = 3;
  c.height = 2;
  pcl::io::savePCDFileBinaryCompressed(dir.file("n.pcd"), c);
  Cloud back;
  readPcd(dir.file("n.pcd"), back);
  ASSERT_EQ(back.size(), 6u);
  EXPECT_EQ(back.width, 3u);
  EXPECT_EQ(back.height, 2u);
  EXPECT_FLOAT_EQ(back[5].y, 10.0f);
  EXPECT_FLOAT_EQ(back[5].intensity, 0.5f);
}

TEST(PcdFormat, WithoutIntensityGivesZero) {
  ScratchDir dir;
  pcl::PointCloud<pcl::PointXYZ> c;
  c.push_back({1.0f, 2.0f, 3.0f});
  pcl::io::savePCDFileBinary(dir.file("xyz.pcd"), c);
  Cloud back;
  readPcd(dir.file("xyz.pcd"), back);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].z, 3.0f);
  EXPECT_EQ(back[0].intensity, 0.0f);
}

TEST(PcdFormat, WithoutXyzIsAnErrorNamingTheFile) {
  ScratchDir dir;
  pcl::PointCloud<pcl::Intensity> c;
  pcl::Intensity i;
  i.intensity = 1.0f;
  c.push_back(i);
  pcl::io::savePCDFileASCII(dir.file("noxyz.pcd"), c);
  Cloud back;
  const std::string msg = errorOf([&] { readPcd(dir.file("noxyz.pcd"), back); });
  EXPECT_NE(msg.find(dir.file("noxyz.pcd")), std::string::npos);
  EXPECT_NE(msg.find("x, y, z"), std::string::npos);
}

TEST(PcdFormat, GarbageIsAnError) {
  ScratchDir dir;
  std::ofstream(dir.file("g.pcd")) << "this is not a point cloud\n";
  Cloud back;
  EXPECT_THROW(readPcd(dir.file("g.pcd"), back), Error);
  EXPECT_THROW(readCloud(dir.file("g.xyz"), back), Error);  // unknown extension
}

TEST(PcdFormat, OusterScanWithExtraFieldsLoadsAsXyzi) {
  PCL_SMAC_REQUIRE_SHARED(path, "ouster128/000000.pcd");
  Cloud c;
  readPcd(path, c);
  EXPECT_EQ(c.width, 1875u);
  EXPECT_EQ(c.height, 128u);
  EXPECT_EQ(c.size(), 240000u);
  float max_i = 0.0f;
  std::size_t finite = 0;
  for (const auto& p : c) {
    max_i = std::max(max_i, p.intensity);
    finite += std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
  }
  EXPECT_GT(max_i, 1.0f);  // uint8 intensity converted, not dropped
  EXPECT_GT(finite, 100000u);
}

TEST(RealScans, SemanticKittiFramesLoadWithTheirLabels) {
  PCL_SMAC_REQUIRE_SHARED(root, "semantickitti");
  const SemanticKittiDataset ds(root);
  ASSERT_EQ(ds.sequences(), std::vector<int>{0});
  const auto names = ds.scanNames(0);
  ASSERT_EQ(names, (std::vector<std::string>{"000000", "000001", "000002"}));
  for (const auto& n : names) {
    Cloud c;
    readBin(ds.scanPath(0, n), c);
    EXPECT_GT(c.size(), 120000u);
    EXPECT_LT(c.size(), 130000u);
    const auto labels = readLabels(ds.labelPath(0, n), static_cast<long long>(c.size()));
    std::size_t cars = 0;
    for (auto l : labels) cars += semanticOf(l) == 10;
    EXPECT_GT(cars, 1000u);
  }
}
