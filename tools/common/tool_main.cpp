#include "tool_main.h"

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <new>

#include <boost/program_options/errors.hpp>

#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/formats.h"

namespace pcl_smac::tools {
namespace {

// AddressSanitizer builds check for leaks when the process exits normally.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kLeakCheckAtExit = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kLeakCheckAtExit = true;
#else
constexpr bool kLeakCheckAtExit = false;
#endif
#else
constexpr bool kLeakCheckAtExit = false;
#endif

int runBody(const char* tool_name, const std::function<int()>& body);

}  // namespace

int runTool(const char* tool_name, const std::function<int()>& body) {
  const int code = runBody(tool_name, body);
  if (kLeakCheckAtExit) return code;
  // The tool's own objects are gone and its files written, closed and renamed: what a normal
  // exit adds is the teardown of the libraries' statics and thread pools (LibTorch, oneDNN,
  // PCL, VTK), a noticeable share of a short run. Flush the streams and leave without it.
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  std::_Exit(code);
}

namespace {

int runBody(const char* tool_name, const std::function<int()>& body) {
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

}  // namespace

std::string withSuffix(const std::string& path, const std::string& suffix) {
  const std::filesystem::path p(path);
  return (p.parent_path() / (p.stem().string() + suffix)).string();
}

void refuseOverwrite(const std::string& input, const std::string& output) {
  if (pcl_smac::samePath(input, output))
    throw pcl_smac::fileError(output, "output would overwrite the input " + input + "; choose another path");
}

}  // namespace pcl_smac::tools
