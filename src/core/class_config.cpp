#include "pcl_smac/core/class_config.h"

#include <algorithm>
#include <set>

#include <yaml-cpp/yaml.h>

#include "pcl_smac/core/io/data_paths.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/read_file.h"
#include "core/io/yaml_fields.h"

namespace pcl_smac {
namespace {

// The thing classes of the SemanticKITTI reference evaluator, by name.
const std::set<std::string> kReferenceThingNames = {
    "car", "bicycle", "motorcycle", "truck", "other-vehicle", "person", "bicyclist", "motorcyclist"};

detail::YamlMap requireKey(const detail::YamlMap& root, const std::string& key) {
  const YAML::Node node = root[key];
  if (!node || !node.IsMap())
    throw fileError(root.source(), "missing or malformed key '" + key + "' (expected a mapping)");
  return detail::YamlMap(node, key, root.source());
}

template <typename K, typename V>
std::map<K, V> readMap(const detail::YamlMap& root, const std::string& key) {
  std::map<K, V> out;
  const detail::YamlMap map = requireKey(root, key);
  for (const auto& e : map.entries()) {
    const std::string where = key + "." + e.name;
    const K k = detail::yamlAs<K>(e.key, where + " (the key)", root.source());
    if (!out.emplace(k, detail::yamlAs<V>(e.value, where, root.source())).second)
      throw fileError(root.source(), "key '" + where + "' appears twice in '" + key + "'");
  }
  return out;
}

}  // namespace

ClassConfig ClassConfig::load(const std::string& path) {
  return parse(readWholeFile(path, "class configuration"), path);
}

ClassConfig ClassConfig::loadDefault() { return load(dataFile("semantic-kitti.yaml")); }

ClassConfig ClassConfig::parse(const std::string& text, const std::string& source) {
  const detail::YamlMap root(detail::loadYaml(text, source), "", source);

  ClassConfig c;
  c.source_ = source;
  c.labels_ = readMap<std::uint32_t, std::string>(root, "labels");
  c.learning_map_ = readMap<std::uint32_t, int>(root, "learning_map");
  c.learning_map_inv_ = readMap<int, std::uint32_t>(root, "learning_map_inv");
  c.learning_ignore_ = readMap<int, bool>(root, "learning_ignore");
  if (root.has("content")) c.content_ = readMap<std::uint32_t, double>(root, "content");
  if (root.has("color_map")) {
    for (const auto& [raw, bgr] : readMap<std::uint32_t, std::vector<int>>(root, "color_map")) {
      if (bgr.size() != 3) throw fileError(source, "color_map entries need 3 values (b, g, r)");
      auto clamp8 = [](int v) { return static_cast<std::uint8_t>(std::clamp(v, 0, 255)); };
      c.colors_rgb_[raw] = {clamp8(bgr[2]), clamp8(bgr[1]), clamp8(bgr[0])};
    }
  }
  if (root["split"].IsMap()) {
    const detail::YamlMap split(root["split"], "split", source);
    for (const auto& e : split.entries())
      c.splits_[e.name] = e.value.IsSequence() ? detail::yamlAs<std::vector<int>>(e.value, "split." + e.name, source)
                                               : std::vector<int>{};
  }
  if (c.learning_map_.empty()) throw fileError(source, "learning_map is empty");

  int max_train = 0;
  std::uint32_t max_raw = 0;
  for (const auto& [raw, train] : c.learning_map_) {
    if (train < 0) throw fileError(source, "negative train id in learning_map");
    if (train > 0xFFFF) throw fileError(source, "train id above 65535 in learning_map");
    if (raw > 0xFFFFu) throw fileError(source, "raw id above 65535 in learning_map");
    max_train = std::max(max_train, train);
    max_raw = std::max(max_raw, raw);
  }
  c.num_classes_ = max_train + 1;
  c.raw_to_train_.assign(max_raw + 1, -1);
  for (const auto& [raw, train] : c.learning_map_) c.raw_to_train_[raw] = train;

  for (int t = 0; t < c.num_classes_; ++t)
    if (!c.learning_map_inv_.count(t))
      throw fileError(source, "learning_map_inv has no entry for train id " + std::to_string(t));

  c.is_ignored_.assign(c.num_classes_, 0);
  c.is_thing_.assign(c.num_classes_, 0);
  for (const auto& [train, ignored] : c.learning_ignore_)
    if (ignored && train >= 0 && train < c.num_classes_) c.is_ignored_[train] = 1;

  if (root.has("things")) {
    const auto ids = detail::yamlAs<std::vector<int>>(root["things"], "things", source);
    for (int t : ids) {
      if (t < 0 || t >= c.num_classes_) throw fileError(source, "'things' has an unknown train id");
      c.is_thing_[t] = 1;
    }
  } else {
    for (int t = 0; t < c.num_classes_; ++t)
      if (kReferenceThingNames.count(c.trainName(t))) c.is_thing_[t] = 1;
  }
  for (int t = 0; t < c.num_classes_; ++t) {
    if (c.is_ignored_[t]) {
      c.ignored_.push_back(t);
      c.is_thing_[t] = 0;
    } else if (c.is_thing_[t]) {
      c.things_.push_back(t);
    } else {
      c.stuff_.push_back(t);
    }
  }
  return c;
}

int ClassConfig::toTrain(std::uint32_t raw) const {
  return raw < raw_to_train_.size() ? raw_to_train_[raw] : -1;
}

std::uint32_t ClassConfig::toRaw(int train_id) const {
  auto it = learning_map_inv_.find(train_id);
  return it == learning_map_inv_.end() ? 0u : it->second;
}

bool ClassConfig::isIgnored(int t) const {
  return t < 0 || t >= num_classes_ || is_ignored_[t] != 0;
}

bool ClassConfig::isThing(int t) const { return t >= 0 && t < num_classes_ && is_thing_[t] != 0; }

std::string ClassConfig::trainName(int train_id) const { return rawName(toRaw(train_id)); }

std::string ClassConfig::rawName(std::uint32_t raw) const {
  auto it = labels_.find(raw);
  return it == labels_.end() ? std::string("unknown") : it->second;
}

Rgb ClassConfig::rawColor(std::uint32_t raw) const {
  auto it = colors_rgb_.find(raw);
  return it == colors_rgb_.end() ? Rgb{0, 0, 0} : it->second;
}

std::vector<double> ClassConfig::trainFrequencies() const {
  std::vector<double> f(num_classes_, 0.0);
  for (const auto& [raw, frac] : content_) {
    const int t = toTrain(raw);
    if (t >= 0) f[t] += frac;
  }
  return f;
}

const std::vector<int>& ClassConfig::split(const std::string& name) const {
  auto it = splits_.find(name);
  if (it == splits_.end()) throw fileError(source_, "no split named '" + name + "'");
  return it->second;
}

}  // namespace pcl_smac
