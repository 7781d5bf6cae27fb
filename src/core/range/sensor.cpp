#include "pcl_smac/core/range/sensor.h"

#include <cmath>
#include <fstream>

#include <yaml-cpp/yaml.h>

#include "pcl_smac/core/io/data_paths.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/read_file.h"
#include "core/range/sensor_calibration_yaml.h"
#include "core/io/yaml_fields.h"

namespace pcl_smac {
namespace {

std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) v[i] = n == 1 ? a : a + (b - a) * i / (n - 1);
  return v;
}

// A spinning sensor's image size, vertical field of view (deg), range limit and mount height.
SensorParams spinningSensor(const char* name, int height, int width, double fov_up_deg,
                            double fov_down_deg, double max_range, double mount_height) {
  SensorParams s;
  s.name = name;
  s.height = height;
  s.width = width;
  s.fov_up_deg = fov_up_deg;
  s.fov_down_deg = fov_down_deg;
  s.max_range = max_range;
  s.mount_height = mount_height;
  return s;
}

}  // namespace

SensorParams SensorParams::hdl64() {
  SensorParams s = spinningSensor("hdl64", 64, 2048, 3.0, -25.0, 120.0, 1.73);
  s.min_range = 0.9;
  // The HDL-64E has two laser blocks: the upper 32 lasers cover +2.0 .. -8.33 deg at
  // about 1/3 deg spacing, the lower 32 cover -8.83 .. -24.8 deg at about 1/2 deg.
  s.beam_elevations_deg = linspace(2.0, -8.33, 32);
  const std::vector<double> lower = linspace(-8.83, -24.8, 32);
  s.beam_elevations_deg.insert(s.beam_elevations_deg.end(), lower.begin(), lower.end());
  return s;
}

SensorParams SensorParams::hdl32() {
  SensorParams s = spinningSensor("hdl32", 32, 1024, 10.0, -30.0, 70.0, 1.84);
  s.beam_elevations_deg = linspace(10.67, -30.67, 32);
  return s;
}

SensorParams SensorParams::vlp16() {
  SensorParams s = spinningSensor("vlp16", 16, 1024, 15.0, -15.0, 100.0, 1.5);
  s.beam_elevations_deg = linspace(15.0, -15.0, 16);
  return s;
}

SensorParams SensorParams::os1_128() {
  SensorParams s = spinningSensor("os1-128", 128, 2048, 22.5, -22.5, 120.0, 1.8);
  s.min_range = 0.3;
  s.beam_elevations_deg = linspace(22.5, -22.5, 128);
  s.range_noise_std = 0.03;
  // Ouster drivers write 8-bit intensity (0-255); scale it to the [0, 1] of KITTI remission.
  s.intensity_scale = 1.0 / 255.0;
  return s;
}

SensorParams SensorParams::hdl64Fitted() {
  SensorParams s = load(dataFile("sensors/hdl64.yaml"));
  s.name = "hdl64";
  return s;
}

std::vector<std::string> SensorParams::presetNames() { return {"hdl64", "hdl64-spec", "hdl32", "vlp16", "os1-128"}; }

SensorParams SensorParams::preset(const std::string& name) {
  if (name == "hdl64" || name == "hdl-64e" || name == "kitti") return hdl64Fitted();
  if (name == "hdl64-spec") return hdl64();
  if (name == "hdl32" || name == "hdl-32e" || name == "nuscenes") return hdl32();
  if (name == "vlp16" || name == "vlp-16") return vlp16();
  if (name == "os1-128" || name == "os1_128" || name == "os128" || name == "ouster128") return os1_128();
  std::string known;
  for (const auto& n : presetNames()) known += (known.empty() ? "" : ", ") + n;
  throw Error("unknown sensor '" + name + "' (known presets: " + known + ", or a .yaml file)");
}

SensorParams SensorParams::load(const std::string& path) {
  const YAML::Node doc = detail::loadYaml(readWholeFile(path, "sensor file"), path);
  if (!doc.IsMap()) throw fileError(path, "sensor file is not a YAML mapping");
  const detail::YamlMap root(doc, "", path);  // keys checked; lookups never throw
  SensorParams s;
  try {
    s = root["base"] ? preset(root["base"].as<std::string>()) : SensorParams();
    s.name = root["name"] ? root["name"].as<std::string>() : path;
    auto get = [&](const char* key, auto& field) {
      root.read(key, field);
    };
    get("height", s.height);
    get("width", s.width);
    get("fov_up_deg", s.fov_up_deg);
    get("fov_down_deg", s.fov_down_deg);
    get("min_range", s.min_range);
    get("max_range", s.max_range);
    get("mount_height", s.mount_height);
    get("mount_pitch_deg", s.mount_pitch_deg);
    get("mount_roll_deg", s.mount_roll_deg);
    get("beam_elevations_deg", s.beam_elevations_deg);
    get("range_noise_std", s.range_noise_std);
    get("dropout_rate", s.dropout_rate);
    get("drop_run_length", s.drop_run_length);
    get("remission_parity", s.remission_parity);
    get("intensity_scale", s.intensity_scale);
    if (root["laser_rows"] && root["laser_rows"].IsScalar() && root["laser_rows"].as<std::string>() == "rank") {
      s.row_assignment = RowAssignment::kLaserRank;  // laser_rows: rank
    } else {
      bool laser_rows = s.rowsByLaser();  // a base preset's mode stands unless the key is given
      get("laser_rows", laser_rows);
      if (!laser_rows) {
        s.row_assignment = RowAssignment::kByElevation;
      } else if (!s.rowsByLaser()) {
        s.row_assignment = RowAssignment::kLaserMedian;
      }
    }
    readSensorCalibration(root, s);
  } catch (const YAML::Exception& e) {
    throw fileError(path, std::string("bad sensor field: ") + e.what());
  } catch (const Error& e) {
    if (std::string(e.what()).rfind(path + ": ", 0) == 0) throw;  // already names the file
    throw fileError(path, e.what());
  }
  try {
    s.validate();
  } catch (const Error& e) {
    throw fileError(path, e.what());
  }
  return s;
}

SensorParams SensorParams::fromNameOrFile(const std::string& s) {
  const auto ends = [&](const std::string& suf) {
    return s.size() >= suf.size() && s.compare(s.size() - suf.size(), suf.size(), suf) == 0;
  };
  if (ends(".yaml") || ends(".yml")) return load(s);
  return preset(s);
}

double SensorParams::fovRad() const { return (fov_up_deg - fov_down_deg) * M_PI / 180.0; }

std::vector<double> SensorParams::beamElevationsDeg() const {
  if (!beam_elevations_deg.empty()) return beam_elevations_deg;
  // Evenly spread, each beam at the centre of its image row.
  std::vector<double> v(height);
  const double step = (fov_up_deg - fov_down_deg) / height;
  for (int i = 0; i < height; ++i) v[i] = fov_up_deg - (i + 0.5) * step;
  return v;
}

void SensorParams::validate() const {
  if (height <= 0 || width <= 0 || height > 4096 || width > 65536)
    throw Error("sensor image size " + std::to_string(height) + " x " + std::to_string(width) +
                " is out of range");
  if (static_cast<long long>(height) * width > kMaxImagePixels)
    throw Error("sensor image size " + std::to_string(height) + " x " + std::to_string(width) +
                " has more than " + std::to_string(kMaxImagePixels) + " pixels");
  if (!(fov_up_deg > fov_down_deg) || fov_up_deg > 90.0 || fov_down_deg < -90.0)
    throw Error("sensor field of view must satisfy -90 <= fov_down_deg < fov_up_deg <= 90");
  if (!(max_range > min_range) || min_range < 0.0) throw Error("sensor needs 0 <= min_range < max_range");
  if (!(intensity_scale > 0.0)) throw Error("sensor intensity_scale must be positive");
  if (!(std::abs(mount_pitch_deg) <= 30.0 && std::abs(mount_roll_deg) <= 30.0))
    throw Error("sensor mount_pitch_deg and mount_roll_deg must be within 30 deg");
  if (range_noise_std < 0.0 || dropout_rate < 0.0 || dropout_rate >= 1.0)
    throw Error("sensor noise parameters out of range");
  if (!(drop_run_length >= 1.0 && drop_run_length <= 10000.0))
    throw Error("sensor drop_run_length must be within [1, 10000] firings");
  if (!(remission_parity >= 0.0 && remission_parity <= 1.0)) throw Error("sensor remission_parity must be within [0, 1]");
  for (double e : beam_elevations_deg)
    if (!std::isfinite(e)) throw Error("sensor beam elevations must be finite");
  validateSensorCalibration(*this);
}

}  // namespace pcl_smac
