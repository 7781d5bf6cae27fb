#pragma once
/// \file labels.h
/// Class configuration read from a SemanticKITTI-format YAML file (the official
/// `semantic-kitti.yaml`), and the panoptic label encoding (semantic id in the low
/// 16 bits, instance id in the high 16 bits). One table, read from the file, used by
/// every stage of the library.

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace pcl_smac {

/// Packs a raw semantic id and an instance id into a SemanticKITTI label.
inline std::uint32_t encodePanoptic(std::uint32_t semantic_raw, std::uint32_t instance) {
  return (semantic_raw & 0xFFFFu) | (instance << 16);
}
/// Raw semantic id (low 16 bits) of a SemanticKITTI label.
inline std::uint32_t semanticOf(std::uint32_t label) { return label & 0xFFFFu; }
/// Instance id (high 16 bits) of a SemanticKITTI label.
inline std::uint32_t instanceOf(std::uint32_t label) { return label >> 16; }

/// An 8-bit colour triple in RGB order.
using Rgb = std::array<std::uint8_t, 3>;

/// The class table of a dataset, as in `semantic-kitti.yaml`: raw ids with names,
/// colours and frequencies, the raw -> train id map and its inverse, the ignored train
/// ids, the sequence split, and the thing / stuff partition of the train ids.
///
/// Things: the optional top-level key `things` (a list of train ids) when the file has
/// one; otherwise the train ids whose names are the eight thing classes of the
/// SemanticKITTI reference evaluator (car, bicycle, motorcycle, truck, other-vehicle,
/// person, bicyclist, motorcyclist), i.e. train ids 1-8 of the official file.
/// Stuff: every other train id that is not ignored.
class ClassConfig {
 public:
  /// Reads a class YAML file. Throws pcl_smac::Error naming the file and the problem.
  static ClassConfig load(const std::string& path);
  /// Parses YAML text; `source` names it in error messages.
  static ClassConfig parse(const std::string& yaml_text, const std::string& source);
  /// The configuration shipped with the project (data/semantic-kitti.yaml), found in
  /// the build tree, the installed share directory, or $PCL_SMAC_DATA_DIR.
  static ClassConfig loadDefault();

  /// Number of train ids (max train id in learning_map + 1), 20 for SemanticKITTI.
  int numClasses() const { return num_classes_; }
  /// Train id of a raw semantic id, or -1 when the raw id is not in learning_map.
  int toTrain(std::uint32_t raw_semantic) const;
  /// Raw id of a train id through learning_map_inv (0 when absent).
  std::uint32_t toRaw(int train_id) const;
  bool isIgnored(int train_id) const;
  bool isThing(int train_id) const;
  bool isStuff(int train_id) const { return !isThing(train_id) && !isIgnored(train_id); }
  /// Whether the raw id appears in learning_map.
  bool knowsRaw(std::uint32_t raw_semantic) const { return toTrain(raw_semantic) >= 0; }

  const std::vector<int>& thingIds() const { return things_; }
  const std::vector<int>& stuffIds() const { return stuff_; }
  const std::vector<int>& ignoredIds() const { return ignored_; }

  /// Name of a train id (the name of its learning_map_inv raw id).
  std::string trainName(int train_id) const;
  /// Name of a raw id ("unknown" when absent).
  std::string rawName(std::uint32_t raw_semantic) const;
  /// Colour of a raw id, converted from the file's BGR to RGB (black when absent).
  Rgb rawColor(std::uint32_t raw_semantic) const;
  /// Colour of a train id (the colour of its learning_map_inv raw id).
  Rgb trainColor(int train_id) const { return rawColor(toRaw(train_id)); }
  /// Point frequency of each train id: the `content` of all raw ids mapped to it.
  std::vector<double> trainFrequencies() const;
  /// Sequences of a split ("train", "valid", "test"); throws when the split is absent.
  const std::vector<int>& split(const std::string& name) const;

  /// Raw tables as read, for tools that print them.
  const std::map<std::uint32_t, std::string>& labels() const { return labels_; }
  const std::map<std::uint32_t, int>& learningMap() const { return learning_map_; }
  const std::map<int, std::uint32_t>& learningMapInv() const { return learning_map_inv_; }
  const std::map<std::uint32_t, double>& content() const { return content_; }
  /// Where the configuration was read from.
  const std::string& source() const { return source_; }

 private:
  std::string source_;
  std::map<std::uint32_t, std::string> labels_;
  std::map<std::uint32_t, Rgb> colors_rgb_;
  std::map<std::uint32_t, double> content_;
  std::map<std::uint32_t, int> learning_map_;
  std::map<int, std::uint32_t> learning_map_inv_;
  std::map<int, bool> learning_ignore_;
  std::map<std::string, std::vector<int>> splits_;
  std::vector<int> raw_to_train_;  // dense lookup up to the largest raw id
  std::vector<int> things_, stuff_, ignored_;
  std::vector<char> is_thing_, is_ignored_;
  int num_classes_ = 0;
};

}  // namespace pcl_smac
