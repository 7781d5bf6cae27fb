#include "pcl_smac/core/eval/panoptic_report.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <utility>
#include <vector>

namespace pcl_smac {
namespace {

// Shortest round-trip digits of |v| (no dot) and the exponent e with |v| = d.ddd x 10^e.
std::pair<std::string, int> shortestDigits(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), std::fabs(v), std::chars_format::scientific);
  const std::string s(buf, res.ptr);
  const auto e_pos = s.find('e');
  std::string digits;
  for (std::size_t i = 0; i < e_pos; ++i)
    if (s[i] != '.') digits += s[i];
  return {digits, std::atoi(s.c_str() + e_pos + 1)};
}

// Shortest round-trip decimal, valid JSON.
std::string jsonNumber(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, res.ptr);
}

std::string jsonString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string percent(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.1f", 100.0 * v);
  return buf;
}

}  // namespace

std::string pyyamlFloat(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  if (v == 0.0) return std::signbit(v) ? "-0.0" : "0.0";
  const auto [digits, e] = shortestDigits(v);
  std::string out = std::signbit(v) ? "-" : "";
  if (e < -4 || e >= 16) {  // Python's repr switches to exponent notation here
    out += digits[0];
    out += '.';
    out += digits.size() > 1 ? digits.substr(1) : "0";  // PyYAML's ".0" for "1e-05"
    char exp[16];
    std::snprintf(exp, sizeof(exp), "e%c%02d", e < 0 ? '-' : '+', std::abs(e));
    return out + exp;
  }
  const int int_digits = e + 1;  // digits before the decimal point (<= 0: leading "0.")
  if (int_digits <= 0) {
    out += "0." + std::string(static_cast<std::size_t>(-int_digits), '0') + digits;
  } else if (static_cast<std::size_t>(int_digits) >= digits.size()) {
    out += digits + std::string(static_cast<std::size_t>(int_digits) - digits.size(), '0') + ".0";
  } else {
    out += digits.substr(0, static_cast<std::size_t>(int_digits)) + "." +
           digits.substr(static_cast<std::size_t>(int_digits));
  }
  return out;
}

std::string scoresYaml(const PanopticResults& r) {
  const std::vector<std::pair<const char*, double>> keys = {
      {"iou_mean", r.miou},       {"pq_dagger", r.pq_dagger}, {"pq_mean", r.pq},
      {"pq_stuff", r.pq_stuff},   {"pq_things", r.pq_things}, {"rq_mean", r.rq},
      {"rq_stuff", r.rq_stuff},   {"rq_things", r.rq_things}, {"sq_mean", r.sq},
      {"sq_stuff", r.sq_stuff},   {"sq_things", r.sq_things}};
  std::string out;
  for (const auto& [k, v] : keys) out += std::string(k) + ": " + pyyamlFloat(v) + "\n";
  return out;
}

std::string resultsJson(const PanopticResults& r) {
  std::ostringstream o;
  o << "{\n";
  const std::vector<std::pair<const char*, double>> means = {
      {"pq_mean", r.pq},          {"pq_dagger", r.pq_dagger},     {"sq_mean", r.sq},
      {"rq_mean", r.rq},          {"iou_mean", r.miou},           {"pq_things", r.pq_things},
      {"sq_things", r.sq_things}, {"rq_things", r.rq_things},     {"iou_things", r.miou_things},
      {"pq_stuff", r.pq_stuff},   {"sq_stuff", r.sq_stuff},       {"rq_stuff", r.rq_stuff},
      {"iou_stuff", r.miou_stuff}};
  for (const auto& [k, v] : means) o << "  " << jsonString(k) << ": " << jsonNumber(v) << ",\n";
  o << "  \"scans\": " << r.scans << ",\n  \"points\": " << r.points << ",\n  \"min_points\": " << r.min_points
    << ",\n  \"classes\": [\n";
  for (std::size_t i = 0; i < r.classes.size(); ++i) {
    const ClassScores& c = r.classes[i];
    o << "    {\"train_id\": " << c.train_id << ", \"name\": " << jsonString(c.name)
      << ", \"kind\": " << (c.is_thing ? "\"thing\"" : "\"stuff\"") << ", \"pq\": " << jsonNumber(c.pq)
      << ", \"sq\": " << jsonNumber(c.sq) << ", \"rq\": " << jsonNumber(c.rq) << ", \"iou\": " << jsonNumber(c.iou)
      << ", \"tp\": " << c.tp << ", \"fp\": " << c.fp << ", \"fn\": " << c.fn
      << ", \"iou_sum\": " << jsonNumber(c.iou_sum) << ", \"sem_tp\": " << c.sem_tp << ", \"sem_fp\": " << c.sem_fp
      << ", \"sem_fn\": " << c.sem_fn << "}" << (i + 1 < r.classes.size() ? "," : "") << "\n";
  }
  o << "  ]\n}\n";
  return o.str();
}

std::string formatSummaryTable(const PanopticResults& r) {
  const std::vector<std::pair<const char*, double>> cols = {
      {"PQ", r.pq},          {"PQ+", r.pq_dagger},  {"RQ", r.rq},          {"SQ", r.sq},
      {"PQ_Th", r.pq_things}, {"RQ_Th", r.rq_things}, {"SQ_Th", r.sq_things}, {"PQ_St", r.pq_stuff},
      {"RQ_St", r.rq_stuff}, {"SQ_St", r.sq_stuff},  {"mIoU", r.miou}};
  std::string head, row;
  char buf[32];
  for (std::size_t i = 0; i < cols.size(); ++i) {
    const char* sep = (i == 4 || i == 7 || i == 10) ? " |" : "";
    std::snprintf(buf, sizeof(buf), "%s%7s", sep, cols[i].first);
    head += buf;
    std::snprintf(buf, sizeof(buf), "%s%7s", sep, percent(cols[i].second).c_str());
    row += buf;
  }
  return head + "\n" + row + "\n";
}

std::string formatClassTable(const PanopticResults& r) {
  std::string out;
  char buf[160];
  std::snprintf(buf, sizeof(buf), "%-14s %-5s %6s %6s %6s %6s %8s %8s %8s\n", "class", "kind", "PQ", "SQ", "RQ",
                "IoU", "TP", "FP", "FN");
  out += buf;
  for (const ClassScores& c : r.classes) {
    std::snprintf(buf, sizeof(buf), "%-14s %-5s %6s %6s %6s %6s %8lld %8lld %8lld\n", c.name.c_str(),
                  c.is_thing ? "thing" : "stuff", percent(c.pq).c_str(), percent(c.sq).c_str(),
                  percent(c.rq).c_str(), percent(c.iou).c_str(), c.tp, c.fp, c.fn);
    out += buf;
  }
  return out;
}

}  // namespace pcl_smac
