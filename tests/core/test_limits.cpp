// Scan size limits (limits.h) and the PCD header pre-check that keeps PCL's reader from
// allocating what a header claims before the data is seen.
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/core/io/limits.h"
#include "test_support.h"

using namespace pcl_smac;
using pcl_smac_test::ScratchDir;
using pcl_smac_test::errorOf;

namespace {

Cloud cloudOf(std::size_t n) {
  Cloud c;
  for (std::size_t i = 0; i < n; ++i) c.push_back(pcl_smac_test::polarPoint(3 + i % 7, i * 1.3, -10 + i % 9));
  return c;
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}


const char* kHeader3 =
    "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\n"
    "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\n";

}  // namespace

TEST(ScanLimits, DefaultIsFiveMillionAndTheEnvironmentOverridesIt) {
  ::unsetenv("PCL_SMAC_MAX_POINTS");
  EXPECT_EQ(ScanLimits::defaults().max_points, 5'000'000u);
  ::setenv("PCL_SMAC_MAX_POINTS", "1234", 1);
  EXPECT_EQ(ScanLimits::defaults().max_points, 1234u);
  ::setenv("PCL_SMAC_MAX_POINTS", "-5", 1);
  EXPECT_EQ(ScanLimits::defaults().max_points, ScanLimits::kDefaultMaxPoints);
  ::setenv("PCL_SMAC_MAX_POINTS", "12abc", 1);
  EXPECT_EQ(ScanLimits::defaults().max_points, ScanLimits::kDefaultMaxPoints);
  ::setenv("PCL_SMAC_MAX_POINTS", "99999999999999", 1);
  EXPECT_EQ(ScanLimits::defaults().max_points, ScanLimits::kAbsoluteMaxPoints);
  ::unsetenv("PCL_SMAC_MAX_POINTS");
}

TEST(ScanLimits, ReadBinAndLabelsRejectScansAboveTheLimitNamingTheCounts) {
  ScratchDir dir;
  writeBin(dir.file("s.bin"), cloudOf(11));
  writeLabels(dir.file("s.label"), std::vector<std::uint32_t>(11, 40));
  ScanLimits limits;
  limits.max_points = 10;
  Cloud cloud = cloudOf(2);
  const std::string msg = errorOf([&] { readBin(dir.file("s.bin"), cloud, limits); });
  EXPECT_NE(msg.find("s.bin"), std::string::npos) << msg;
  EXPECT_NE(msg.find("has 11 points, more than the limit of 10"), std::string::npos) << msg;
  EXPECT_EQ(cloud.size(), 2u);  // untouched on failure
  EXPECT_NE(errorOf([&] { readLabels(dir.file("s.label"), -1, limits); }).find("11 labels"), std::string::npos);
  limits.max_points = 11;
  readBin(dir.file("s.bin"), cloud, limits);
  EXPECT_EQ(cloud.size(), 11u);
  EXPECT_EQ(readLabels(dir.file("s.label"), 11, limits).size(), 11u);
  ::setenv("PCL_SMAC_MAX_POINTS", "5", 1);
  EXPECT_NE(errorOf([&] { readCloud(dir.file("s.bin"), cloud); }).find("limit of 5"), std::string::npos);
  ::unsetenv("PCL_SMAC_MAX_POINTS");
}

TEST(ScanLimits, ReadPcdAcceptsEveryEncodingWithinTheLimit) {
  ScratchDir dir;
  const Cloud c = cloudOf(40);
  for (auto enc : {PcdEncoding::Ascii, PcdEncoding::Binary, PcdEncoding::BinaryCompressed}) {
    writePcd(dir.file("c.pcd"), c, enc);
    Cloud back;
    ScanLimits limits;
    limits.max_points = 40;
    readPcd(dir.file("c.pcd"), back, limits);
    ASSERT_EQ(back.size(), 40u);
    EXPECT_NEAR(back[7].x, c[7].x, 1e-4);
    limits.max_points = 39;
    EXPECT_NE(errorOf([&] { readPcd(dir.file("c.pcd"), back, limits); }).find("declares 40 points"),
              std::string::npos);
  }
}

TEST(PcdHeaderGuard, RejectsHeadersThatWouldMakePclAllocateGigabytes) {
  ScratchDir dir;
  Cloud cloud;
  // The fuzzer's find: a field size of 2^31 - 1 made PCL size a 10 GB buffer for 5 points.
  writeText(dir.file("size.pcd"),
            "VERSION 0.7\nFIELDS x y z r\nSIZE 4 4 4 2147483647\nTYPE F F F U\nCOUNT 1 1 1 1\n"
            "WIDTH 5\nHEIGHT 1\nPOINTS 5\nDATA binary\n" + std::string(80, '\0'));
  EXPECT_NE(errorOf([&] { readPcd(dir.file("size.pcd"), cloud); }).find("field size"), std::string::npos);
  // A header claiming 4 million points over 30 bytes of binary data.
  writeText(dir.file("trunc.pcd"),
            "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 4000000\nHEIGHT 1\n"
            "POINTS 4000000\nDATA binary\n" + std::string(30, '\0'));
  EXPECT_NE(errorOf([&] { readPcd(dir.file("trunc.pcd"), cloud); }).find("truncated"), std::string::npos);
  // binary_compressed data whose stored uncompressed size is 4 GB.
  std::string data(16, '\0');
  const std::uint32_t sizes[2] = {8, 0xFFFFFFF0u};
  std::memcpy(data.data(), sizes, 8);
  writeText(dir.file("lzf.pcd"), std::string(kHeader3) + "DATA binary_compressed\n" + data);
  EXPECT_NE(errorOf([&] { readPcd(dir.file("lzf.pcd"), cloud); }).find("corrupt binary_compressed"),
            std::string::npos);
  // A header of no points whose binary_compressed data still claims 3.7 GB: PCL allocates
  // the claimed size whatever the header says.
  std::string empty_data(16, '\0');
  const std::uint32_t empty_sizes[2] = {8, 3764404232u};
  std::memcpy(empty_data.data(), empty_sizes, 8);
  writeText(dir.file("lzf0.pcd"), "VERSION 0.7\nFIELDS x y z\nDATA binary_compressed\n" + empty_data);
  EXPECT_NE(errorOf([&] { readPcd(dir.file("lzf0.pcd"), cloud); }).find("corrupt binary_compressed"),
            std::string::npos);
  // Counts that do not parse, fields declared twice as many times as sizes.
  writeText(dir.file("count.pcd"),
            "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 -1\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n");
  EXPECT_NE(errorOf([&] { readPcd(dir.file("count.pcd"), cloud); }).find("field count"), std::string::npos);
  writeText(dir.file("n.pcd"), "VERSION 0.7\nFIELDS x y z\nSIZE 4 4\nDATA ascii\n");
  EXPECT_NE(errorOf([&] { readPcd(dir.file("n.pcd"), cloud); }).find("2 entries for 3 fields"), std::string::npos);
  writeText(dir.file("nodata.pcd"), "VERSION 0.7\nFIELDS x y z\n");
  EXPECT_NE(errorOf([&] { readPcd(dir.file("nodata.pcd"), cloud); }).find("no DATA"), std::string::npos);
  // A well-formed small ascii file still reads.
  writeText(dir.file("ok.pcd"), std::string(kHeader3) + "DATA ascii\n1 2 3\n4 5 6\nnan nan nan\n");
  readPcd(dir.file("ok.pcd"), cloud);
  EXPECT_EQ(cloud.size(), 3u);
  EXPECT_FLOAT_EQ(cloud[1].y, 5.0f);
}

TEST(PcdHeaderGuard, RejectsHeadersWhoseEntriesMakePclWritePastItsBuffer) {
  // PCL applies header entries in file order and sizes the records from the last SIZE
  // but the value types from TYPE; valgrind showed its ascii reader writing past the
  // buffer for each of these (the fuzzer's heap corruption in fuzz_read_pcd).
  ScratchDir dir;
  Cloud cloud;
  const std::string body = "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3 4\n1 2 3 4\n";
  const struct {
    const char* name;
    std::string header;
    const char* message;
  } cases[] = {
      {"size_after_type.pcd", "FIELDS x y z intensity\nSIZE 8 8 8 8\nTYPE F F F F\nSIZE 1 1 1 1\n", "'SIZE' is repeated or out of order"},
      {"fields_twice.pcd", "FIELDS x y\nSIZE 4 4\nTYPE F F\nFIELDS x y z intensity\nCOUNT 1 1 1 1\n", "'FIELDS' is repeated or out of order"},
      {"size_no_type.pcd", "FIELDS x y z intensity\nSIZE 1 1 1 1\n", "SIZE without TYPE"},
      {"float_of_one_byte.pcd", "FIELDS x y z intensity\nSIZE 1 4 4 4\nTYPE F F F F\n", "field type F of size 1"},
      {"count_before_type.pcd", "FIELDS x y z intensity\nSIZE 4 4 4 4\nCOUNT 1 1 1 1\nTYPE F F F F\n", "COUNT before SIZE and TYPE"},
      // PCL keeps reading entries after DATA: this COUNT doubles the records after POINTS
      // sized the buffer.
      {"count_after_data.pcd", "FIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\nCOUNT 2 2 2 2\n", "line 9: 'COUNT' after DATA"},
      // PCL stops reading the header at the first line that is not an entry.
      {"junk_line.pcd", "FIELDS x y z intensity\njunk\n", "line 3: not a header entry"},
      {"blank_line.pcd", "FIELDS x y z intensity\n  \t\n", "line 3: not a header entry"},
  };
  for (const auto& c : cases) {
    writeText(dir.file(c.name), "VERSION 0.7\n" + c.header + body);
    const std::string msg = errorOf([&] { readPcd(dir.file(c.name), cloud); });
    EXPECT_NE(msg.find(c.message), std::string::npos) << c.name << ": " << msg;
    EXPECT_NE(msg.find(c.name), std::string::npos) << msg;
  }
  // The same entries once each and in order read, also with a leading vertical tab that
  // PCL trims (the guard must parse the same tokens PCL does).
  writeText(dir.file("ok.pcd"), "VERSION 0.7\n\vFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n" + body);
  readPcd(dir.file("ok.pcd"), cloud);
  EXPECT_EQ(cloud.size(), 2u);
  EXPECT_FLOAT_EQ(cloud[1].intensity, 4.0f);
}

TEST(PcdHeaderGuard, EverySeedOfThePcdFuzzerReads) {
  // The seed corpus (ascii, binary, binary_compressed, organised, Ouster-like uint16
  // reflectivity with double xyz) must stay valid input, or the fuzzer starts blind.
  const std::filesystem::path seeds = std::filesystem::path(PCL_SMAC_SOURCE_DIR) / "fuzz/corpus/fuzz_read_pcd";
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(seeds)) {
    Cloud cloud;
    EXPECT_NO_THROW(readPcd(entry.path().string(), cloud)) << entry.path();
    EXPECT_GT(cloud.size(), 0u) << entry.path();
    ++n;
  }
  EXPECT_GE(n, 4);
}

TEST(PcdHeaderGuard, EveryFuzzerRegressionIsRefusedNamingTheFile) {
  // Inputs that once made PCL's reader write past its buffer (fuzz/regressions): each must
  // now be refused before PCL reads its data.
  const std::filesystem::path dir = std::filesystem::path(PCL_SMAC_SOURCE_DIR) / "fuzz/regressions/fuzz_read_pcd";
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    Cloud cloud;
    const std::string msg = errorOf([&] { readPcd(entry.path().string(), cloud); });
    EXPECT_NE(msg.find(entry.path().string()), std::string::npos) << entry.path() << ": '" << msg << "'";
    ++n;
  }
  EXPECT_GE(n, 7);
}
