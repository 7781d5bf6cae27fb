#pragma once
// Helpers shared by the test folders: scratch directories, paths to data, small clouds.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/formats.h"

namespace pcl_smac_test {

/// The whole content of a file ("" when it cannot be read).
inline std::string fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// A fresh directory under the system temp dir, removed when the object dies.
class ScratchDir {
 public:
  ScratchDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("pcl_smac_test_" + std::to_string(::getpid()) + "_" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }
  /// Number of entries in the directory (to check that nothing partial was left).
  std::size_t entryCount() const {
    return static_cast<std::size_t>(std::distance(std::filesystem::directory_iterator(path_),
                                                  std::filesystem::directory_iterator()));
  }

 private:
  std::filesystem::path path_;
};

/// ../shared/data, or an empty string when absent (tests then GTEST_SKIP()).
inline std::string sharedData(const std::string& relative) {
  const std::string p = std::string(PCL_SMAC_SHARED_DATA) + "/" + relative;
  return std::filesystem::exists(p) ? p : std::string();
}

#define PCL_SMAC_REQUIRE_SHARED(var, relative)                                    \
  const std::string var = ::pcl_smac_test::sharedData(relative);              \
  if (var.empty()) GTEST_SKIP() << "../shared/data/" << relative << " is absent"

/// A point at range r, azimuth atan2(y, x) = az_deg, elevation el_deg.
inline pcl::PointXYZI polarPoint(double r, double az_deg, double el_deg, float intensity = 0.5f) {
  const double az = az_deg * M_PI / 180.0, el = el_deg * M_PI / 180.0;
  pcl::PointXYZI p;
  p.x = static_cast<float>(r * std::cos(el) * std::cos(az));
  p.y = static_cast<float>(r * std::cos(el) * std::sin(az));
  p.z = static_cast<float>(r * std::sin(el));
  p.intensity = intensity;
  return p;
}

/// One sweep per elevation (degrees, top to bottom) of `points` points at range 10 m, in laser
/// order as a KITTI .bin stores them: each sweeps the azimuth once, counter-clockwise from the
/// front (0 -> 180, -180 -> 0). A laser's elevation is its own plus amplitude * sin(azimuth).
inline pcl_smac::Cloud laserOrderCloud(const std::vector<double>& elevations_deg, int points, double amplitude) {
  pcl_smac::Cloud c;
  for (const double el : elevations_deg)
    for (int i = 0; i < points; ++i) {
      const double u = (i + 0.5) * 360.0 / points;
      const double az = u < 180.0 ? u : u - 360.0;
      c.push_back(polarPoint(10.0, az, el + amplitude * std::sin(az * M_PI / 180.0)));
    }
  return c;
}

/// A cloud built point by point from polar coordinates, with a ground-truth label per point.
struct LabelledScan {
  pcl_smac::Cloud cloud;
  std::vector<std::uint32_t> labels;

  void add(double r, double az_deg, double el_deg, std::uint32_t label, float intensity = 0.5f) {
    cloud.push_back(polarPoint(r, az_deg, el_deg, intensity));
    labels.push_back(label);
  }
};

/// A file in this process's scratch directory, which is removed when the process exits.
inline std::string processScratchFile(const std::string& name) {
  static const ScratchDir dir;
  return dir.file(name);
}

/// The message of the pcl_smac::Error that `f` throws, or "" when it throws none.
inline std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const pcl_smac::Error& e) {
    return e.what();
  }
  return "";
}

/// Runs `load` on every file of fuzz/regressions/<target>/: a file named refused_* must be
/// refused with exactly pcl_smac::Error naming the file, any other must load without one.
/// Returns how many were refused.
inline int checkFuzzRegressions(const std::string& target, const std::function<void(const std::string&)>& load) {
  const std::filesystem::path dir = std::filesystem::path(PCL_SMAC_SOURCE_DIR) / "fuzz/regressions" / target;
  int refused = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string path = entry.path().string();
    const bool must_refuse = entry.path().filename().string().rfind("refused_", 0) == 0;
    const std::string msg = errorOf([&] { load(path); });  // any other exception fails the test
    if (must_refuse) {
      EXPECT_EQ(msg.rfind(path + ": ", 0), 0u) << path << ": '" << msg << "'";
      ++refused;
    } else {
      EXPECT_EQ(msg, "") << path;
    }
  }
  return refused;
}

/// `f` throws a pcl_smac::Error whose message starts with "`source`: " and contains `needle`.
inline void expectErrorContaining(const std::function<void()>& f, const std::string& source, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "expected pcl_smac::Error containing '" << needle << "'";
  } catch (const pcl_smac::Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(source + ": ", 0), 0u) << "does not start with " << source << ": " << what;
    EXPECT_NE(what.find(needle), std::string::npos) << what;
  }
}

}  // namespace pcl_smac_test
