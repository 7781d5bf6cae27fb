#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "pcl_smac/core/io/atomic_file.h"
#include "pcl_smac/core/error.h"
#include "core/range/sensor_calibration_yaml.h"

namespace pcl_smac {
namespace {

constexpr const char* kLaserColumns = "[elevation_deg, origin_z, sin_deg, cos_deg, firings, drop_rate]";

std::vector<double> numbers(const YAML::Node& node, const std::string& what) {
  if (!node.IsSequence()) throw Error(what + " must be a list of numbers");
  std::vector<double> out;
  for (const auto& v : node) {
    if (!v.IsScalar()) throw Error(what + " must be a list of numbers");
    out.push_back(v.as<double>());
  }
  return out;
}

}  // namespace

double RemissionTransfer::apply(double remission) const {
  if (from.size() < 2) return remission;
  if (remission <= from.front()) return to.front();
  if (remission >= from.back()) return to.back();
  // The first quantile not below `remission` (from[0] < remission < from.back() here).
  return applyAt(remission,
                 static_cast<std::size_t>(std::lower_bound(from.begin() + 1, from.end(), remission) - from.begin()));
}

double RemissionTransfer::applyAt(double remission, std::size_t hi) const {
  const double span = from[hi] - from[hi - 1];
  const double t = span > 0.0 ? (remission - from[hi - 1]) / span : 1.0;
  return to[hi - 1] + t * (to[hi] - to[hi - 1]);
}

RemissionTransferTable::RemissionTransferTable(const RemissionTransfer& transfer, int bins) : transfer_(&transfer) {
  const std::vector<double>& from = transfer.from;
  if (from.size() < 2 || bins < 1 || !(from.back() > from.front())) return;
  lo_ = from.front();
  const double step = (from.back() - from.front()) / bins;
  inv_step_ = 1.0 / step;
  first_.resize(static_cast<std::size_t>(bins));
  for (int b = 0; b < bins; ++b)
    first_[static_cast<std::size_t>(b)] = static_cast<std::uint32_t>(
        std::lower_bound(from.begin() + 1, from.end(), lo_ + b * step) - from.begin());
}

double RemissionTransferTable::apply(double remission) const {
  const std::vector<double>& from = transfer_->from;
  if (first_.empty() || !(remission > from.front()) || !(remission < from.back())) return transfer_->apply(remission);
  // The bin below the one `remission` falls in starts below it whatever the rounding of the
  // bin's computation, so the segment is at or after its first index.
  const double b = (remission - lo_) * inv_step_;
  const std::size_t bin = std::min(first_.size() - 1, static_cast<std::size_t>(std::max(0.0, b - 1.0)));
  std::size_t hi = first_[bin];
  while (from[hi] < remission) ++hi;
  return transfer_->applyAt(remission, hi);
}

RemissionRangeRow SensorParams::remissionAtRange(double range) const {
  const std::vector<RemissionRangeRow>& t = remission_by_range;
  if (t.empty()) return {range, 1.0, 0.0};
  if (range <= t.front().range) return {range, t.front().gain, t.front().zero};
  if (range >= t.back().range) return {range, t.back().gain, t.back().zero};
  const auto hi = std::upper_bound(t.begin(), t.end(), range,
                                   [](double r, const RemissionRangeRow& row) { return r < row.range; });
  const RemissionRangeRow& a = *(hi - 1);
  const RemissionRangeRow& b = *hi;
  const double w = (range - a.range) / (b.range - a.range);
  return {range, a.gain + w * (b.gain - a.gain), a.zero + w * (b.zero - a.zero)};
}

void readSensorCalibration(const detail::YamlMap& root, SensorParams& s) {
  if (const YAML::Node lasers = root["lasers"]) {
    if (!lasers.IsSequence()) throw Error("'lasers' must be a list of " + std::string(kLaserColumns));
    s.lasers.clear();
    for (std::size_t i = 0; i < lasers.size(); ++i) {
      const std::vector<double> v = numbers(lasers[i], "laser " + std::to_string(i));
      if (v.size() != 6) throw Error("laser " + std::to_string(i) + " needs 6 numbers " + kLaserColumns);
      if (v[4] != std::floor(v[4])) throw Error("laser " + std::to_string(i) + ": firings must be a whole number");
      s.lasers.push_back({v[0], v[1], v[2], v[3], static_cast<int>(std::clamp(v[4], -1.0, 1e7)), v[5], {}});
    }
  }
  if (const YAML::Node sectors = root["laser_sector_drop"]) {
    if (!sectors.IsSequence() || sectors.size() != s.lasers.size())
      throw Error("'laser_sector_drop' needs one list per laser (" + std::to_string(s.lasers.size()) + ")");
    for (std::size_t i = 0; i < sectors.size(); ++i)
      s.lasers[i].sector_drop = numbers(sectors[i], "laser_sector_drop " + std::to_string(i));
  }
  if (const YAML::Node gains = root["laser_remission_gain"]) {
    const std::vector<double> v = numbers(gains, "laser_remission_gain");
    if (v.size() != s.lasers.size())
      throw Error("'laser_remission_gain' needs one value per laser (" + std::to_string(s.lasers.size()) + ")");
    for (std::size_t i = 0; i < v.size(); ++i) s.lasers[i].remission_gain = v[i];
  }
  if (const YAML::Node rows = root["remission_by_range"]) {
    if (!rows.IsSequence()) throw Error("'remission_by_range' must be a list of [range, gain, zero]");
    s.remission_by_range.clear();
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const std::vector<double> v = numbers(rows[i], "remission_by_range row " + std::to_string(i));
      if (v.size() != 3) throw Error("remission_by_range row " + std::to_string(i) + " needs 3 numbers [range, gain, zero]");
      s.remission_by_range.push_back({v[0], v[1], v[2]});
    }
  }
  if (const YAML::Node transfer = root["remission_transfer"]) {
    if (!transfer.IsMap()) throw Error("'remission_transfer' must map raw class ids to {from: [...], to: [...]}");
    s.remission_transfer.clear();
    const detail::YamlMap classes(transfer, "remission_transfer", root.source());  // no duplicate or complex keys
    for (const auto& entry : classes.entries()) {
      const int id = detail::yamlAs<int>(entry.key, classes.path(entry.name), root.source());
      const std::string what = "remission_transfer " + std::to_string(id);
      if (!entry.value.IsMap()) throw Error(what + " needs 'from' and 'to'");
      const detail::YamlMap table(entry.value, classes.path(entry.name), root.source());
      if (!table["from"] || !table["to"]) throw Error(what + " needs 'from' and 'to'");
      s.remission_transfer[id] = {numbers(table["from"], what + " from"), numbers(table["to"], what + " to")};
    }
  }
}

void validateSensorCalibration(const SensorParams& s) {
  if (!s.lasers.empty() && static_cast<int>(s.lasers.size()) < s.height)
    throw Error("sensor has " + std::to_string(s.lasers.size()) + " fitted lasers, fewer than its " +
                std::to_string(s.height) + " image rows");
  for (std::size_t i = 0; i < s.lasers.size(); ++i) {
    const LaserGeometry& l = s.lasers[i];
    const std::string name = "laser " + std::to_string(i);
    if (!std::isfinite(l.elevation_deg) || std::abs(l.elevation_deg) > 90.0)
      throw Error(name + ": elevation_deg must be within [-90, 90]");
    if (!std::isfinite(l.origin_z) || std::abs(l.origin_z) > 1.0) throw Error(name + ": origin_z must be within 1 m");
    if (!std::isfinite(l.sin_deg) || !std::isfinite(l.cos_deg) || std::abs(l.sin_deg) > 10.0 ||
        std::abs(l.cos_deg) > 10.0)
      throw Error(name + ": tilt terms must be within 10 deg");
    if (l.firings < 0 || l.firings > 65536) throw Error(name + ": firings must be within [0, 65536]");
    if (!(l.drop_rate >= 0.0 && l.drop_rate < 1.0)) throw Error(name + ": drop_rate must be within [0, 1)");
    if (l.sector_drop.size() > 4096) throw Error(name + ": more than 4096 drop sectors");
    for (double d : l.sector_drop)
      if (!(d >= 0.0 && d <= 1.0)) throw Error(name + ": sector drops must be within [0, 1]");
    if (!(l.remission_gain > 0.0 && l.remission_gain <= 10.0)) throw Error(name + ": remission gain must be within (0, 10]");
  }
  if (s.remission_by_range.size() > 4096) throw Error("remission_by_range: more than 4096 rows");
  for (std::size_t i = 0; i < s.remission_by_range.size(); ++i) {
    const RemissionRangeRow& r = s.remission_by_range[i];
    const std::string name = "remission_by_range row " + std::to_string(i);
    if (!std::isfinite(r.range) || r.range < 0.0 || r.range > 10000.0) throw Error(name + ": range must be within [0, 10000] m");
    if (i > 0 && !(r.range > s.remission_by_range[i - 1].range)) throw Error(name + ": ranges must ascend strictly");
    if (!(r.gain >= 0.0 && r.gain <= 10.0)) throw Error(name + ": gain must be within [0, 10]");
    if (!(r.zero >= 0.0 && r.zero <= 1.0)) throw Error(name + ": zero must be within [0, 1]");
  }
  for (const auto& [id, t] : s.remission_transfer) {
    const std::string name = "remission_transfer " + std::to_string(id);
    if (t.from.size() < 2 || t.from.size() != t.to.size())
      throw Error(name + ": 'from' and 'to' need the same length, at least 2");
    for (std::size_t i = 0; i < t.from.size(); ++i) {
      if (!std::isfinite(t.from[i]) || !std::isfinite(t.to[i]) || t.to[i] < 0.0 || t.to[i] > 1.0)
        throw Error(name + ": values must be finite and 'to' within [0, 1]");
      if (i > 0 && (t.from[i] < t.from[i - 1] || t.to[i] < t.to[i - 1])) throw Error(name + ": values must ascend");
    }
  }
}

void writeSensorFile(const std::string& path, const SensorParams& s, const std::vector<std::string>& header) {
  s.validate();
  std::ostringstream o;
  o << std::setprecision(9);
  for (const auto& line : header) o << "# " << line << "\n";
  o << "name: " << s.name << "\nheight: " << s.height << "\nwidth: " << s.width << "\nfov_up_deg: " << s.fov_up_deg
    << "\nfov_down_deg: " << s.fov_down_deg << "\nmin_range: " << s.min_range << "\nmax_range: " << s.max_range
    << "\nmount_height: " << s.mount_height << "\nmount_pitch_deg: " << s.mount_pitch_deg
    << "\nmount_roll_deg: " << s.mount_roll_deg << "\nrange_noise_std: " << s.range_noise_std
    << "\ndropout_rate: " << s.dropout_rate << "\nintensity_scale: " << s.intensity_scale << "\n";
  if (s.drop_run_length != 1.0) o << "drop_run_length: " << s.drop_run_length << "\n";
  if (s.remission_parity != 0.0) o << "remission_parity: " << s.remission_parity << "\n";
  if (s.rowsByLaser()) o << "laser_rows: " << (s.row_assignment == RowAssignment::kLaserRank ? "rank" : "true") << "\n";
  if (!s.beam_elevations_deg.empty()) {
    o << "beam_elevations_deg: [";
    for (std::size_t i = 0; i < s.beam_elevations_deg.size(); ++i) o << (i ? ", " : "") << s.beam_elevations_deg[i];
    o << "]\n";
  }
  if (!s.lasers.empty()) {
    o << "# one laser per line, top to bottom: " << kLaserColumns << "\nlasers:\n";
    for (const LaserGeometry& l : s.lasers)
      o << "  - [" << l.elevation_deg << ", " << l.origin_z << ", " << l.sin_deg << ", " << l.cos_deg << ", "
        << l.firings << ", " << l.drop_rate << "]\n";
  }
  if (!s.lasers.empty() && !s.lasers.front().sector_drop.empty()) {
    o << "# per laser, the share of returns lost in each azimuth sector (from azimuth -pi)\nlaser_sector_drop:\n";
    for (const LaserGeometry& l : s.lasers) {
      o << "  - [";
      for (std::size_t i = 0; i < l.sector_drop.size(); ++i) o << (i ? ", " : "") << l.sector_drop[i];
      o << "]\n";
    }
  }
  if (std::any_of(s.lasers.begin(), s.lasers.end(), [](const LaserGeometry& l) { return l.remission_gain != 1.0; })) {
    o << "# per laser, top to bottom, the raw remission's gain before the transfer\nlaser_remission_gain: [";
    for (std::size_t i = 0; i < s.lasers.size(); ++i) o << (i ? ", " : "") << s.lasers[i].remission_gain;
    o << "]\n";
  }
  if (!s.remission_transfer.empty()) {
    o << "# raw class id: simulated remission quantiles 'from' -> real remission quantiles 'to'\n"
      << "remission_transfer:\n";
    for (const auto& [id, t] : s.remission_transfer) {
      o << "  " << id << ":\n";
      for (const auto* part : {&t.from, &t.to}) {
        o << "    " << (part == &t.from ? "from" : "to") << ": [";
        for (std::size_t i = 0; i < part->size(); ++i) o << (i ? ", " : "") << (*part)[i];
        o << "]\n";
      }
    }
  }
  if (!s.remission_by_range.empty()) {
    o << "# remission by range, applied after the transfer: [range_m, gain, zero probability]\nremission_by_range:\n";
    for (const RemissionRangeRow& r : s.remission_by_range) o << "  - [" << r.range << ", " << r.gain << ", " << r.zero << "]\n";
  }
  const std::string text = o.str();
  writeFileAtomic(path, text.data(), text.size());
}

}  // namespace pcl_smac
