#pragma once
/// \file tool_main.h
/// Shared entry point of the command-line tools: runs the tool body, turns exceptions
/// into one clear line on stderr and a non-zero exit code (1 bad input, 2 bad usage).

#include <functional>
#include <string>

namespace pcl_smac::tools {

/// Thrown by tools for command-line misuse (exit code 2).
struct UsageError {
  std::string message;
};

/// Runs `body`, catching pcl_smac::Error, Boost.Program_options errors, UsageError and
/// std::exception (printed as "<tool>: error: <message>"), then ends the process with the
/// exit code after flushing the standard streams, without the libraries' static teardown
/// (in AddressSanitizer builds it returns the code, so that the leak check at exit runs).
int runTool(const char* tool_name, const std::function<int()>& body);

/// `path` with its extension replaced by `suffix` ("out.pcd", "_key.csv" -> "out_key.csv").
std::string withSuffix(const std::string& path, const std::string& suffix);

/// Throws pcl_smac::Error when `output` names the same file as `input`.
void refuseOverwrite(const std::string& input, const std::string& output);

}  // namespace pcl_smac::tools
