#pragma once
// Internal to pcl_smac_core: YAML access through which nothing but pcl_smac::Error naming the
// file escapes. yaml-cpp throws its own exception types from conversions and accepts keys that
// no parameter file means (complex `? a: b` keys, sequences, null, the same key twice); the
// parsers read every document and mapping through these instead.
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "pcl_smac/core/error.h"

namespace pcl_smac::detail {

/// Parses `text` as one YAML document. Throws pcl_smac::Error "<source>: malformed YAML: ..."
/// when yaml-cpp cannot (syntax, undefined aliases, nesting too deep).
YAML::Node loadYaml(const std::string& text, const std::string& source);

/// `node` converted to T. Throws pcl_smac::Error "<source>: key '<key>' has a value of the
/// wrong type" when yaml-cpp cannot convert it.
template <typename T>
T yamlAs(const YAML::Node& node, const std::string& key, const std::string& source) {
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    throw fileError(source, "key '" + key + "' has a value of the wrong type");
  }
}

/// A YAML mapping whose keys were checked: each is a plain scalar (no complex, sequence,
/// mapping or null key) and none appears twice. Lookups never throw.
class YamlMap {
 public:
  struct Entry {
    std::string name;  ///< the key as written
    YAML::Node key;    ///< the key node (for keys that are numbers)
    YAML::Node value;
  };

  /// Throws pcl_smac::Error naming `source` when `node` is not a mapping or a key is not
  /// acceptable. `where` names the mapping in messages: its key path, empty for the document.
  YamlMap(const YAML::Node& node, const std::string& where, const std::string& source);

  /// The entries in file order.
  const std::vector<Entry>& entries() const { return entries_; }
  bool has(const std::string& key) const;
  /// The value of `key`; an undefined node (false in a condition) when there is none.
  YAML::Node operator[](const std::string& key) const;
  /// Sets `value` from `key` when the mapping has it (see yamlAs); returns whether it had.
  template <typename T>
  bool read(const std::string& key, T& value) const {
    const Entry* e = find(key);
    if (e) value = yamlAs<T>(e->value, path(key), source_);
    return e != nullptr;
  }
  /// "<where>.<key>", or the key alone in the document's mapping.
  std::string path(const std::string& key) const { return where_.empty() ? key : where_ + "." + key; }
  const std::string& source() const { return source_; }

 private:
  const Entry* find(const std::string& key) const;

  std::vector<Entry> entries_;
  std::string where_, source_;
};

}  // namespace pcl_smac::detail
