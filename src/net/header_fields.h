#pragma once
/// \file header_fields.h
/// The "key value" lines that model files and training checkpoints start with, up to a line
/// "end" (internal to the network library).
#include <charconv>
#include <cstddef>
#include <istream>
#include <map>
#include <string>

#include "pcl_smac/core/error.h"

namespace pcl_smac::net::detail {

/// Reads "key value" lines from `in` into `fields` (a line without a space gives the key with
/// an empty value) until a line "end". Returns false when the stream ends first; throws
/// pcl_smac::Error naming `source` when a key appears twice (which one counts would be a guess).
inline bool readHeaderFields(std::istream& in, std::map<std::string, std::string>& fields,
                             const std::string& source) {
  std::string line;
  while (std::getline(in, line)) {
    if (line == "end") return true;
    const auto sp = line.find(' ');
    const std::string key = line.substr(0, sp);
    if (!fields.emplace(key, sp == std::string::npos ? "" : line.substr(sp + 1)).second)
      throw fileError(source, "header field '" + key + "' appears twice");
  }
  return false;
}

/// The field `key` as a non-negative whole number (a byte count, a step); throws
/// pcl_smac::Error naming `source` when it is absent, empty, signed, not a number or too large.
inline std::size_t countField(const std::map<std::string, std::string>& fields, const std::string& key,
                              const std::string& source) {
  const auto it = fields.find(key);
  if (it == fields.end()) throw fileError(source, "header field '" + key + "' is missing");
  const std::string& v = it->second;
  std::size_t n = 0;
  const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), n);
  if (v.empty() || ec != std::errc() || end != v.data() + v.size())
    throw fileError(source, "header field '" + key + "' is not a whole number: '" + v + "'");
  return n;
}

}  // namespace pcl_smac::net::detail
