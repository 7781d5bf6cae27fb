#pragma once
// Runs a built command-line tool and captures its exit code and combined output.
#include <array>
#include <cstdio>
#include <string>
#include <vector>

#include <sys/wait.h>

namespace pcl_smac_test {

struct ToolResult {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr together
};

inline std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// The build tree's path of a tool (tools/).
inline std::string toolPath(const std::string& name) { return std::string(PCL_SMAC_TOOLS_DIR) + "/" + name; }

/// Runs PCL_SMAC_TOOLS_DIR/<tool> (or an absolute path) with `args`; `prefix` is put in
/// front of the command (e.g. "ulimit -f 10;").
inline ToolResult runTool(const std::string& tool, const std::vector<std::string>& args,
                          const std::string& prefix = "") {
  std::string cmd = prefix + " " + shellQuote(tool.front() == '/' ? tool : std::string(PCL_SMAC_TOOLS_DIR) + "/" + tool);
  for (const auto& a : args) cmd += " " + shellQuote(a);
  cmd += " 2>&1";
  ToolResult r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

}  // namespace pcl_smac_test
