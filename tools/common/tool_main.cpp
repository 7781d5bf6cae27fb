#include "tool_main.h"

#include <csignal>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <new>

#include <boost/program_options/errors.hpp>

#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/formats.h"

namespace pcl_smac::tools {

int runTool(const char* tool_name, const std::function<int()>& body) {
  // A file-size limit (ulimit -f) or a full quota must surface as a failed write (EFBIG)
  // that the atomic writers report and clean up, not kill the tool mid-write.
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    return body();
  } catch (const UsageError& e) {
    std::fprintf(stderr, "%s: usage error: %s (see --help)\n", tool_name, e.message.c_str());
    return 2;
  } catch (const boost::program_options::error& e) {
    std::fprintf(stderr, "%s: usage error: %s (see --help)\n", tool_name, e.what());
    return 2;
  } catch (const pcl_smac::Error& e) {
    std::fprintf(stderr, "%s: error: %s\n", tool_name, e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "%s: error: out of memory\n", tool_name);
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", tool_name, e.what());
    return 1;
  }
}

std::string withSuffix(const std::string& path, const std::string& suffix) {
  const std::filesystem::path p(path);
  return (p.parent_path() / (p.stem().string() + suffix)).string();
}

void refuseOverwrite(const std::string& input, const std::string& output) {
  if (pcl_smac::samePath(input, output))
    throw pcl_smac::fileError(output, "output would overwrite the input " + input + "; choose another path");
}

}  // namespace pcl_smac::tools
