// smac_model_info: what a model file says besides its weights (architecture, sensor, input
// normalisation, SMA / BFS parameters, remission input, provenance), and, with --out, a copy
// with the weights unchanged and
//  --sensor: the sensor description replaced by a sensor file of the same range image (the
//    simulator's fields, fitted lasers, ray drop and remission transfer, change; what the
//    network sees does not);
//  --remission-input: what the remission channel carries at inference (per-pixel,
//    scan-mean, or both passes averaged: for a model trained with remission dropout).
#include <cstdio>
#include <sstream>

#include <boost/program_options.hpp>

#include "common/parse_options.h"
#include "common/tool_main.h"
#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/net/model_io.h"

namespace po = boost::program_options;
using namespace pcl_smac;

namespace {

void printInfo(const std::string& path, net::LoadedModel& m) {
  const net::ModelInfo& i = m.info;
  const SensorParams& s = i.sensor;
  std::printf("model %s\n", path.c_str());
  std::printf("  network: %s, %lld parameters\n", i.config.describe().c_str(),
              static_cast<long long>(net::parameterCount(*m.net)));
  std::printf("  sensor %s: %d x %d image, fov %+.3g / %+.3g deg, intensity x %.6g\n", s.name.c_str(), s.height,
              s.width, s.fov_up_deg, s.fov_down_deg, s.intensity_scale);
  std::printf("    simulated as: %zu fitted lasers%s, %zu remission transfers, mount %.3g m, range %.3g-%.3g m\n",
              s.lasers.size(), !s.lasers.empty() && !s.lasers.front().sector_drop.empty() ? " with sector drop" : "",
              s.remission_transfer.size(), s.mount_height, s.min_range, s.max_range);
  const char* projection = "by elevation";
  if (s.row_assignment == pcl_smac::RowAssignment::kLaserMedian)
    projection = "laser rows (each laser in the row of its median elevation)";
  if (s.row_assignment == pcl_smac::RowAssignment::kLaserRank)
    projection = "laser rows by rank (one row per laser, in elevation order)";
  std::printf("    projection: %s\n", projection);
  std::printf("  input normalisation (range, x, y, z, remission): mean");
  for (float v : i.normalization.mean) std::printf(" %.4g", v);
  std::printf(", std");
  for (float v : i.normalization.std) std::printf(" %.4g", v);
  std::printf("\n  remission input: %s\n", net::toString(i.remission_input).c_str());
  std::printf("  BatchNorm statistics: %s\n", net::toString(i.batch_norm_statistics).c_str());
  std::printf("  SMA cell %.3g m, kernel %d; BFS radius %.3g m\n", i.sma.cell_size, i.sma.kernel_size, i.bfs_radius);
  for (const auto& [k, v] : i.notes) std::printf("  %s: %s\n", k.c_str(), v.c_str());
}

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// Throws unless `replacement` projects scans exactly as `current` does.
void requireSameImage(const SensorParams& current, const SensorParams& replacement, const std::string& sensor_arg) {
  const auto differ = [&](const char* what, double a, double b) {
    if (a != b)
      throw Error("sensor " + sensor_arg + " has " + what + " " + number(b) + ", the model's has " + number(a) +
                  ": the network would see another image (retrain instead)");
  };
  differ("height", current.height, replacement.height);
  differ("width", current.width, replacement.width);
  differ("fov_up_deg", current.fov_up_deg, replacement.fov_up_deg);
  differ("fov_down_deg", current.fov_down_deg, replacement.fov_down_deg);
  differ("intensity_scale", current.intensity_scale, replacement.intensity_scale);
}

/// The value of `flag` read by `parse` (nothing when the flag was not given); a word `parse`
/// refuses is a usage error naming the flag.
template <typename T>
std::optional<T> parseSetting(const std::string& word, const char* flag, T (*parse)(const std::string&)) {
  if (word.empty()) return std::nullopt;
  try {
    return parse(word);
  } catch (const Error& e) {
    throw tools::UsageError{std::string(flag) + ": " + e.what()};
  }
}

}  // namespace

int main(int argc, char** argv) {
  return tools::runTool("smac_model_info", [&]() {
    std::string model, sensor_arg, remission_arg, statistics_arg, out;
    po::options_description opts(
        "Usage: smac_model_info MODEL.smac [--sensor SENSOR] [--remission-input MODE] [--batch-norm-statistics S] "
        "[--out NEW.smac]");
    opts.add_options()("help,h", "show this help")
        ("model", po::value(&model), "model file")
        ("sensor", po::value(&sensor_arg), "with --out: the sensor (preset or YAML) the copy describes; same image size, field of view and intensity scale")
        ("remission-input", po::value(&remission_arg), "with --out: per-pixel, scan-mean or both (the two passes averaged)")
        ("batch-norm-statistics", po::value(&statistics_arg), "with --out: running (estimated in training) or scan (each scan's own, at inference)")
        ("out", po::value(&out), "the model file to write, with --sensor, --remission-input and/or --batch-norm-statistics");
    po::positional_options_description pos;
    pos.add("model", 1);
    const std::optional<po::variables_map> vm = tools::parseOptions(argc, argv, opts, &pos);
    if (!vm) return 0;
    if (model.empty()) throw tools::UsageError{"need MODEL.smac"};
    const bool changes = !sensor_arg.empty() || !remission_arg.empty() || !statistics_arg.empty();
    if (changes != !out.empty())
      throw tools::UsageError{"--out goes with --sensor, --remission-input and/or --batch-norm-statistics"};
    const auto remission = parseSetting(remission_arg, "--remission-input", &net::parseRemissionInput);
    const auto statistics = parseSetting(statistics_arg, "--batch-norm-statistics", &net::parseBatchNormStatistics);
    net::LoadedModel m = net::readModel(model, ClassConfig::loadDefault().numClasses());
    if (out.empty()) {
      printInfo(model, m);
      return 0;
    }
    tools::refuseOverwrite(model, out);
    if (!sensor_arg.empty()) {
      const SensorParams sensor = SensorParams::fromNameOrFile(sensor_arg);
      requireSameImage(m.info.sensor, sensor, sensor_arg);
      m.info.notes["sensor_restamped"] = sensor_arg + " (was " + m.info.sensor.name + ")";
      m.info.sensor = sensor;
    }
    if (remission) {
      m.info.notes["remission_input_set"] = net::toString(*remission) + " (was " +
                                            net::toString(m.info.remission_input) + ")";
      m.info.remission_input = *remission;
    }
    if (statistics) {
      m.info.notes["batch_norm_statistics_set"] = net::toString(*statistics) + " (was " +
                                                  net::toString(m.info.batch_norm_statistics) + ")";
      m.info.batch_norm_statistics = *statistics;
    }
    net::saveModel(out, m.net, m.info);
    std::printf("wrote %s: the weights of %s, sensor %s, remission input %s, BatchNorm statistics %s\n", out.c_str(),
                model.c_str(), m.info.sensor.name.c_str(), net::toString(m.info.remission_input).c_str(),
                net::toString(m.info.batch_norm_statistics).c_str());
    return 0;
  });
}
