#pragma once
/// \file dataset.h
/// The SemanticKITTI directory layout: `<root>/sequences/NN/velodyne/*.bin`,
/// `.../labels/*.label`, and predictions under `<pred>/sequences/NN/predictions/*.label`.

#include <string>
#include <vector>

namespace pcl_smac {

/// Two-digit sequence name ("08" for 8), as the dataset writes them.
std::string sequenceName(int sequence);
/// Parses "00,08" or "0-7,9" into sequence numbers; throws on malformed text.
std::vector<int> parseSequenceList(const std::string& text);

/// A SemanticKITTI-layout dataset root. Listing is by file name, sorted.
class SemanticKittiDataset {
 public:
  /// Throws pcl_smac::Error when `root/sequences` does not exist.
  explicit SemanticKittiDataset(std::string root);

  const std::string& root() const { return root_; }
  /// Sequence numbers present under root/sequences (directories named by digits).
  std::vector<int> sequences() const;
  /// Scan names (file stems such as "000123") of velodyne/*.bin in a sequence.
  std::vector<std::string> scanNames(int sequence) const;
  std::string scanPath(int sequence, const std::string& name) const;
  std::string labelPath(int sequence, const std::string& name) const;
  /// Whether labels/<name>.label exists.
  bool hasLabels(int sequence, const std::string& name) const;

 private:
  std::string root_;
};

/// One scan file of a dataset, with its labels when it has them.
struct ScanFile {
  std::string scan;    ///< Path of the point cloud (.bin or .pcd).
  std::string labels;  ///< Path of its .label file, empty when it has none.
  std::string id;      ///< "NN/name" in the SemanticKITTI layout, the file stem otherwise.
};

/// Every scan under `root`, sorted, in any of three layouts: SemanticKITTI
/// (`root/sequences/NN/velodyne/*.bin` with `labels/*.label`), flat (`root/velodyne/*.bin`
/// with `root/labels/*.label`), or a plain folder of `.bin` / `.pcd` files (no labels).
/// Throws pcl_smac::Error naming `root` when it holds none of them.
std::vector<ScanFile> listScanFiles(const std::string& root);

/// `<pred_root>/sequences/NN/predictions/<name>.label`.
std::string predictionPath(const std::string& pred_root, int sequence, const std::string& name);
/// `<root>/sequences/NN/<kind>/<name><extension>` for any per-sequence folder.
std::string sequenceFilePath(const std::string& root, int sequence, const std::string& kind,
                             const std::string& name, const std::string& extension);
/// Stems of the files with `extension` in a directory, sorted (empty when absent).
std::vector<std::string> listStems(const std::string& directory, const std::string& extension);

}  // namespace pcl_smac
