#include "sensor_header_fields.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <vector>

#include "pcl_smac/core/error.h"

namespace pcl_smac::net::detail {
namespace {

constexpr const char* kRemissionPrefix = "sensor_remission_transfer_";
constexpr int kLaserFields = 6;  // elevation, origin z, sin, cos, firings, drop rate

void writeList(std::ostream& out, const char* key, const std::vector<double>& v) {
  out << key << " ";
  for (std::size_t i = 0; i < v.size(); ++i) out << (i ? "," : "") << v[i];
  out << "\n";
}

const std::string& field(const std::map<std::string, std::string>& f, const std::string& key, const std::string& source) {
  const auto it = f.find(key);
  if (it == f.end()) throw fileError(source, "model header has no '" + key + "'");
  return it->second;
}

double parseDouble(const std::string& text, const std::string& key, const std::string& source) {
  double v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v))
    throw fileError(source, "model header: bad value '" + text + "' for '" + key + "'");
  return v;
}

int parseInt(const std::string& text, const std::string& key, const std::string& source) {
  int v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size())
    throw fileError(source, "model header: bad value '" + text + "' for '" + key + "'");
  return v;
}

/// A comma-separated list of finite numbers; an empty value is the empty list.
std::vector<double> parseList(const std::string& text, const std::string& key, const std::string& source) {
  std::vector<double> v;
  if (text.empty()) return v;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    v.push_back(parseDouble(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start), key, source));
    if (comma == std::string::npos) return v;
    start = comma + 1;
  }
}

double number(const std::map<std::string, std::string>& f, const std::string& key, const std::string& source) {
  return parseDouble(field(f, key, source), key, source);
}

}  // namespace

void writeSensorFields(std::ostream& out, const SensorParams& s) {
  const auto old_precision = out.precision(std::numeric_limits<double>::max_digits10);
  out << "sensor_name " << (s.name.empty() ? "custom" : s.name) << "\n";
  out << "sensor_height " << s.height << "\nsensor_width " << s.width << "\n";
  out << "sensor_fov_up_deg " << s.fov_up_deg << "\nsensor_fov_down_deg " << s.fov_down_deg << "\n";
  out << "sensor_intensity_scale " << s.intensity_scale << "\n";
  if (s.rowsByLaser())
    out << "sensor_laser_rows " << (s.row_assignment == RowAssignment::kLaserRank ? 2 : 1) << "\n";  // before: by elevation
  out << "sensor_min_range " << s.min_range << "\nsensor_max_range " << s.max_range << "\n";
  out << "sensor_mount_height " << s.mount_height << "\nsensor_mount_pitch_deg " << s.mount_pitch_deg
      << "\nsensor_mount_roll_deg " << s.mount_roll_deg << "\n";
  out << "sensor_range_noise_std " << s.range_noise_std << "\nsensor_dropout_rate " << s.dropout_rate << "\n";
  if (s.drop_run_length != 1.0) out << "sensor_drop_run_length " << s.drop_run_length << "\n";  // files before it: 1
  if (s.remission_parity != 0.0) out << "sensor_remission_parity " << s.remission_parity << "\n";  // files before it: 0
  writeList(out, "sensor_beam_elevations_deg", s.beam_elevations_deg);
  std::vector<double> lasers, sector_drop;
  const std::size_t sectors = s.lasers.empty() ? 0 : s.lasers.front().sector_drop.size();
  for (const LaserGeometry& l : s.lasers) {
    lasers.insert(lasers.end(), {l.elevation_deg, l.origin_z, l.sin_deg, l.cos_deg, static_cast<double>(l.firings), l.drop_rate});
    sector_drop.insert(sector_drop.end(), l.sector_drop.begin(), l.sector_drop.end());
  }
  writeList(out, "sensor_lasers", lasers);
  out << "sensor_laser_sectors " << sectors << "\n";
  writeList(out, "sensor_laser_sector_drop", sector_drop);
  if (std::any_of(s.lasers.begin(), s.lasers.end(), [](const LaserGeometry& l) { return l.remission_gain != 1.0; })) {
    std::vector<double> gains;  // model files before it have none: every gain 1
    for (const LaserGeometry& l : s.lasers) gains.push_back(l.remission_gain);
    writeList(out, "sensor_laser_remission_gain", gains);
  }
  if (!s.remission_by_range.empty()) {
    std::vector<double> rows;
    for (const RemissionRangeRow& r : s.remission_by_range) rows.insert(rows.end(), {r.range, r.gain, r.zero});
    writeList(out, "sensor_remission_by_range", rows);
  }
  for (const auto& [id, t] : s.remission_transfer) {
    std::vector<double> both = t.from;
    both.insert(both.end(), t.to.begin(), t.to.end());
    writeList(out, (kRemissionPrefix + std::to_string(id)).c_str(), both);
  }
  out.precision(old_precision);
}

SensorParams readSensorFields(const std::map<std::string, std::string>& f, const std::string& source) {
  SensorParams s = SensorParams::hdl64();
  const std::string& name = field(f, "sensor_name", source);
  const bool complete = f.count("sensor_min_range") > 0;
  if (!complete) {
    // An older model file: the named preset supplies what the header does not say.
    try {
      s = SensorParams::preset(name);
    } catch (const Error&) {
    }
  } else {
    s.beam_elevations_deg.clear();
  }
  s.name = name;
  s.height = parseInt(field(f, "sensor_height", source), "sensor_height", source);
  s.width = parseInt(field(f, "sensor_width", source), "sensor_width", source);
  s.fov_up_deg = number(f, "sensor_fov_up_deg", source);
  s.fov_down_deg = number(f, "sensor_fov_down_deg", source);
  s.intensity_scale = number(f, "sensor_intensity_scale", source);
  if (f.count("sensor_laser_rows")) {
    const int rows = parseInt(field(f, "sensor_laser_rows", source), "sensor_laser_rows", source);
    if (rows < 0 || rows > 2)
      throw fileError(source, "sensor_laser_rows must be 0, 1 or 2, not " + std::to_string(rows));
    s.row_assignment = rows == 2   ? RowAssignment::kLaserRank
                       : rows == 1 ? RowAssignment::kLaserMedian
                                   : RowAssignment::kByElevation;
  }
  if (complete) {
    s.min_range = number(f, "sensor_min_range", source);
    s.max_range = number(f, "sensor_max_range", source);
    s.mount_height = number(f, "sensor_mount_height", source);
    s.mount_pitch_deg = number(f, "sensor_mount_pitch_deg", source);
    s.mount_roll_deg = number(f, "sensor_mount_roll_deg", source);
    s.range_noise_std = number(f, "sensor_range_noise_std", source);
    s.dropout_rate = number(f, "sensor_dropout_rate", source);
    if (f.count("sensor_drop_run_length")) s.drop_run_length = number(f, "sensor_drop_run_length", source);
    if (f.count("sensor_remission_parity")) s.remission_parity = number(f, "sensor_remission_parity", source);
    s.beam_elevations_deg = parseList(field(f, "sensor_beam_elevations_deg", source), "sensor_beam_elevations_deg", source);
    const std::vector<double> lasers = parseList(field(f, "sensor_lasers", source), "sensor_lasers", source);
    if (lasers.size() % kLaserFields != 0)
      throw fileError(source, "model header: 'sensor_lasers' needs " + std::to_string(kLaserFields) + " values per laser");
    const std::size_t n_lasers = lasers.size() / kLaserFields;
    const int sectors = parseInt(field(f, "sensor_laser_sectors", source), "sensor_laser_sectors", source);
    const std::vector<double> drop =
        parseList(field(f, "sensor_laser_sector_drop", source), "sensor_laser_sector_drop", source);
    if (sectors < 0 || drop.size() != n_lasers * static_cast<std::size_t>(sectors))
      throw fileError(source, "model header: 'sensor_laser_sector_drop' needs 'sensor_laser_sectors' values per laser");
    for (std::size_t i = 0; i < n_lasers; ++i) {
      const double* v = lasers.data() + i * kLaserFields;
      LaserGeometry l;
      l.elevation_deg = v[0], l.origin_z = v[1], l.sin_deg = v[2], l.cos_deg = v[3], l.drop_rate = v[5];
      if (v[4] != std::floor(v[4]) || std::abs(v[4]) > 1e9)
        throw fileError(source, "model header: a laser's firings in 'sensor_lasers' are not a whole number");
      l.firings = static_cast<int>(v[4]);
      l.sector_drop.assign(drop.begin() + static_cast<std::ptrdiff_t>(i * sectors),
                           drop.begin() + static_cast<std::ptrdiff_t>((i + 1) * sectors));
      s.lasers.push_back(std::move(l));
    }
    if (f.count("sensor_laser_remission_gain")) {
      const std::vector<double> gains =
          parseList(field(f, "sensor_laser_remission_gain", source), "sensor_laser_remission_gain", source);
      if (gains.size() != s.lasers.size())
        throw fileError(source, "model header: 'sensor_laser_remission_gain' needs one value per laser in 'sensor_lasers'");
      for (std::size_t i = 0; i < gains.size(); ++i) s.lasers[i].remission_gain = gains[i];
    }
    if (f.count("sensor_remission_by_range")) {  // model files before it have none
      const std::vector<double> rows =
          parseList(field(f, "sensor_remission_by_range", source), "sensor_remission_by_range", source);
      if (rows.size() % 3 != 0)
        throw fileError(source, "model header: 'sensor_remission_by_range' needs 3 values per row (range, gain, zero)");
      for (std::size_t i = 0; i < rows.size(); i += 3) s.remission_by_range.push_back({rows[i], rows[i + 1], rows[i + 2]});
    }
    const std::string prefix = kRemissionPrefix;
    for (auto it = f.lower_bound(prefix); it != f.end() && it->first.rfind(prefix, 0) == 0; ++it) {
      const int id = parseInt(it->first.substr(prefix.size()), it->first, source);
      const std::vector<double> both = parseList(it->second, it->first, source);
      if (both.size() % 2 != 0) throw fileError(source, "model header: '" + it->first + "' needs as many 'to' as 'from' values");
      RemissionTransfer t;
      t.from.assign(both.begin(), both.begin() + static_cast<std::ptrdiff_t>(both.size() / 2));
      t.to.assign(both.begin() + static_cast<std::ptrdiff_t>(both.size() / 2), both.end());
      s.remission_transfer[id] = std::move(t);
    }
  }
  try {
    s.validate();
  } catch (const Error& e) {
    throw fileError(source, std::string("model header: ") + e.what());
  }
  return s;
}

}  // namespace pcl_smac::net::detail
