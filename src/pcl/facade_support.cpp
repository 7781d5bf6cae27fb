// The facade's non-template support: finding the shipped model and loading model files,
// the only place that sees the network library.
#include "pcl_smac/facade_support.h"

#include <algorithm>
#include <filesystem>
#include <vector>

#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/data_paths.h"

#ifdef PCL_SMAC_HAVE_NET
#include "pcl_smac/net/net_backend.h"
#endif

namespace pcl_smac {

std::string defaultModelPath() {
  namespace fs = std::filesystem;
  std::string dir;
  try {
    dir = dataDirectory() + "/models";
  } catch (const Error&) {
    return "";
  }
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return "";
  if (fs::is_regular_file(dir + "/default.smac", ec)) return dir + "/default.smac";
  std::vector<std::string> models;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (entry.is_regular_file() && entry.path().extension() == ".smac") models.push_back(entry.path().string());
  std::sort(models.begin(), models.end());
  return models.empty() ? "" : models.front();
}

bool facadeHasNetwork() {
#ifdef PCL_SMAC_HAVE_NET
  return true;
#else
  return false;
#endif
}

std::shared_ptr<SemanticBackend> loadModelBackend(const std::string& path) {
#ifdef PCL_SMAC_HAVE_NET
  net::registerBackend();
#endif
  return loadSemanticBackend(path);  // throws, naming the file, when no loader is linked
}

}  // namespace pcl_smac
