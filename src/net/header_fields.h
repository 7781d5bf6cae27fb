#pragma once
/// \file header_fields.h
/// The "key value" lines that model files and training checkpoints start with, up to a line
/// "end" (internal to the network library).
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

}  // namespace pcl_smac::net::detail
