#include "pcl_smac/core/io/read_file.h"

#include <fstream>
#include <iterator>

#include "pcl_smac/core/error.h"

namespace pcl_smac {

std::string readWholeFile(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw fileError(path, "cannot open the " + what);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw fileError(path, "cannot read the " + what);
  return bytes;
}

}  // namespace pcl_smac
