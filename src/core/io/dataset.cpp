#include "pcl_smac/core/io/dataset.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "pcl_smac/core/error.h"

namespace fs = std::filesystem;

namespace pcl_smac {

std::string sequenceName(int sequence) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%02d", sequence);
  return buf;
}

std::vector<int> parseSequenceList(const std::string& text) {
  std::vector<int> out;
  std::stringstream ss(text);
  std::string item;
  auto toInt = [&](const std::string& s) {
    int v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || s.front() == '-' || ec != std::errc() || end != s.data() + s.size())
      throw Error("bad sequence list '" + text + "': '" + s + "' is not a sequence number");
    return v;
  };
  while (std::getline(ss, item, ',')) {
    const auto dash = item.find('-');
    if (dash == std::string::npos) {
      out.push_back(toInt(item));
    } else {
      const int a = toInt(item.substr(0, dash)), b = toInt(item.substr(dash + 1));
      if (b < a) throw Error("bad sequence range '" + item + "'");
      for (int s = a; s <= b; ++s) out.push_back(s);
    }
  }
  if (out.empty()) throw Error("empty sequence list");
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

SemanticKittiDataset::SemanticKittiDataset(std::string root) : root_(std::move(root)) {
  if (!fs::is_directory(fs::path(root_) / "sequences"))
    throw fileError(root_, "not a SemanticKITTI dataset (no 'sequences' directory)");
}

std::vector<int> SemanticKittiDataset::sequences() const {
  std::vector<int> out;
  for (const auto& e : fs::directory_iterator(fs::path(root_) / "sequences")) {
    const std::string n = e.path().filename().string();
    if (e.is_directory() && !n.empty() && n.size() <= 9 &&
        std::all_of(n.begin(), n.end(), [](unsigned char c) { return std::isdigit(c); }))
      out.push_back(std::stoi(n));
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::string> listStems(const std::string& directory, const std::string& extension) {
  std::vector<std::string> out;
  std::error_code ec;
  if (!fs::is_directory(directory, ec)) return out;
  for (const auto& e : fs::directory_iterator(directory, ec))
    if (e.is_regular_file() && e.path().extension() == extension) out.push_back(e.path().stem().string());
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::string> SemanticKittiDataset::scanNames(int sequence) const {
  return listStems((fs::path(root_) / "sequences" / sequenceName(sequence) / "velodyne").string(), ".bin");
}

std::string sequenceFilePath(const std::string& root, int sequence, const std::string& kind,
                             const std::string& name, const std::string& extension) {
  return (fs::path(root) / "sequences" / sequenceName(sequence) / kind / (name + extension)).string();
}

std::string SemanticKittiDataset::scanPath(int sequence, const std::string& name) const {
  return sequenceFilePath(root_, sequence, "velodyne", name, ".bin");
}

std::string SemanticKittiDataset::labelPath(int sequence, const std::string& name) const {
  return sequenceFilePath(root_, sequence, "labels", name, ".label");
}

bool SemanticKittiDataset::hasLabels(int sequence, const std::string& name) const {
  return fs::exists(labelPath(sequence, name));
}

std::string predictionPath(const std::string& pred_root, int sequence, const std::string& name) {
  return sequenceFilePath(pred_root, sequence, "predictions", name, ".label");
}

std::vector<ScanFile> listScanFiles(const std::string& root) {
  std::vector<ScanFile> out;
  const auto labelled = [&](const fs::path& dir, const std::string& id_prefix) {
    for (const auto& name : listStems((dir / "velodyne").string(), ".bin")) {
      const fs::path label = dir / "labels" / (name + ".label");
      out.push_back({(dir / "velodyne" / (name + ".bin")).string(), fs::exists(label) ? label.string() : "",
                     id_prefix + name});
    }
  };
  std::error_code ec;
  if (fs::is_directory(fs::path(root) / "sequences", ec)) {
    const SemanticKittiDataset ds(root);
    for (const int s : ds.sequences())
      labelled(fs::path(root) / "sequences" / sequenceName(s), sequenceName(s) + "/");
  } else if (fs::is_directory(fs::path(root) / "velodyne", ec)) {
    labelled(fs::path(root), "");
  } else if (fs::is_directory(root, ec)) {
    for (const char* ext : {".bin", ".pcd"})
      for (const auto& name : listStems(root, ext)) out.push_back({(fs::path(root) / (name + ext)).string(), "", name});
    std::sort(out.begin(), out.end(), [](const ScanFile& a, const ScanFile& b) { return a.scan < b.scan; });
  } else {
    throw fileError(root, "no such directory");
  }
  if (out.empty())
    throw fileError(root, "holds no scans (expected sequences/NN/velodyne/*.bin, velodyne/*.bin, or *.bin / *.pcd files)");
  return out;
}

}  // namespace pcl_smac
