#include "pcl_smac/core/io/data_paths.h"

#include <cstdlib>
#include <filesystem>
#include <vector>

#include "pcl_smac/core/error.h"

#ifndef PCL_SMAC_INSTALL_DATA_DIR
#define PCL_SMAC_INSTALL_DATA_DIR ""
#endif
#ifndef PCL_SMAC_SOURCE_DATA_DIR
#define PCL_SMAC_SOURCE_DATA_DIR ""
#endif

namespace pcl_smac {

std::string dataDirectory() {
  namespace fs = std::filesystem;
  std::vector<std::string> tried;
  if (const char* env = std::getenv("PCL_SMAC_DATA_DIR")) {
    if (fs::is_directory(env)) return env;
    tried.push_back(std::string(env) + " ($PCL_SMAC_DATA_DIR)");
  }
  // The source tree first, so a build tree never reads a stale installed copy.
  for (const char* dir : {PCL_SMAC_SOURCE_DATA_DIR, PCL_SMAC_INSTALL_DATA_DIR}) {
    if (*dir == '\0') continue;
    if (fs::is_directory(fs::path(dir)) && fs::exists(fs::path(dir) / "semantic-kitti.yaml"))
      return dir;
    tried.push_back(dir);
  }
  std::string msg = "pcl_smac data directory not found; tried:";
  for (const auto& t : tried) msg += " " + t;
  throw Error(msg + " (set PCL_SMAC_DATA_DIR)");
}

std::string dataFile(const std::string& relative) {
  const std::string path = dataDirectory() + "/" + relative;
  if (!std::filesystem::exists(path)) throw fileError(path, "bundled data file not found");
  return path;
}

}  // namespace pcl_smac
