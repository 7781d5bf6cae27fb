#include "core/io/yaml_fields.h"

#include <set>

namespace pcl_smac::detail {

YAML::Node loadYaml(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw fileError(source, std::string("malformed YAML: ") + e.what());
  }
}

YamlMap::YamlMap(const YAML::Node& node, const std::string& where, const std::string& source)
    : where_(where), source_(source) {
  if (!node.IsDefined() || !node.IsMap())
    throw fileError(source, where.empty() ? "not a YAML mapping" : "'" + where + "' must be a mapping");
  const std::string in = where.empty() ? "" : " in '" + where + "'";
  std::set<std::string> seen;
  for (const auto& kv : node) {
    const YAML::Node& key = kv.first;
    if (!key.IsScalar()) {
      const char* what = key.IsNull() ? "an empty (null) key" : key.IsSequence() ? "a sequence as a key"
                                                                                 : "a mapping as a key";
      const int line = key.Mark().line;
      throw fileError(source, std::string(what) + in + " (keys must be plain names)" +
                                  (line >= 0 ? " at line " + std::to_string(line + 1) : std::string()));
    }
    const std::string& name = key.Scalar();
    if (!seen.insert(name).second) throw fileError(source, "key '" + path(name) + "' appears twice");
    entries_.push_back({name, key, kv.second});
  }
}

const YamlMap::Entry* YamlMap::find(const std::string& key) const {
  for (const Entry& e : entries_)
    if (e.name == key) return &e;
  return nullptr;
}

bool YamlMap::has(const std::string& key) const { return find(key) != nullptr; }

YAML::Node YamlMap::operator[](const std::string& key) const {
  const Entry* e = find(key);
  return e ? e->value : YAML::Node(YAML::NodeType::Undefined);
}

}  // namespace pcl_smac::detail
