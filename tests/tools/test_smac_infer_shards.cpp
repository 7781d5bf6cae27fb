// smac_infer --rank R --world-size N (docs/distributed.md): the shares of two ranks are
// disjoint, follow the rule (scan number R modulo N over the sequences in order), and
// together are byte for byte the single-process predictions; a share re-run finds its
// work done. Four simulated HDL-64E scans in two sequences, the shipped model, one thread.
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_support.h"
#include "tools/tool_runner.h"

namespace fs = std::filesystem;
using pcl_smac_test::runTool;
using pcl_smac_test::ScratchDir;

namespace {

const std::string kInfer = pcl_smac_test::toolPath("smac_infer");
const std::string kSimulate = pcl_smac_test::toolPath("smac_simulate");

/// Relative path -> bytes of every file under `root`.
std::map<std::string, std::string> filesUnder(const std::string& root) {
  std::map<std::string, std::string> out;
  if (!fs::exists(root)) return out;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    out[fs::relative(e.path(), root).string()] = std::string(std::istreambuf_iterator<char>(in), {});
  }
  return out;
}

}  // namespace

TEST(SmacInferShards, TwoSharesAreExactlyTheSingleProcessPredictions) {
  if (!fs::exists(kInfer) || !fs::exists(kSimulate)) GTEST_SKIP() << "smac_infer or smac_simulate is not built";
  ScratchDir dir;
  const std::string data = dir.file("data");
  const auto sim = runTool(kSimulate, {"--out", data, "--sequences", "00,01", "--scans", "2", "--seed", "11",
                                       "--threads", "1"});
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const std::vector<std::string> common{"--dataset", data, "--threads", "1"};
  const auto run = [&](const std::string& out, std::vector<std::string> extra) {
    std::vector<std::string> args = common;
    args.push_back("--output");
    args.push_back(out);
    args.insert(args.end(), extra.begin(), extra.end());
    return runTool(kInfer, args);
  };
  const auto one = run(dir.file("one"), {});
  ASSERT_EQ(one.exit_code, 0) << one.output;
  const auto s0 = run(dir.file("shard0"), {"--rank", "0", "--world-size", "2"});
  ASSERT_EQ(s0.exit_code, 0) << s0.output;
  const auto s1 = run(dir.file("shard1"), {"--rank", "1", "--world-size", "2"});
  ASSERT_EQ(s1.exit_code, 0) << s1.output;

  const auto single = filesUnder(dir.file("one")), a = filesUnder(dir.file("shard0")), b = filesUnder(dir.file("shard1"));
  ASSERT_EQ(single.size(), 4u);
  // The rule: scans numbered 0..3 over sequence 00 then 01; rank 0 takes the even numbers.
  const std::set<std::string> expect_a{"sequences/00/predictions/000000.label", "sequences/01/predictions/000000.label"};
  std::set<std::string> got_a;
  for (const auto& [name, bytes] : a) got_a.insert(name);
  EXPECT_EQ(got_a, expect_a);
  EXPECT_EQ(a.size() + b.size(), single.size());
  for (const auto* shard : {&a, &b})
    for (const auto& [name, bytes] : *shard) {
      ASSERT_TRUE(single.count(name)) << name << " is not in the single-process output";
      EXPECT_TRUE(bytes == single.at(name)) << name << " differs from the single-process prediction";
    }
  for (const auto& [name, bytes] : single) EXPECT_TRUE(a.count(name) + b.count(name) == 1) << name;

  // A share re-run alone has nothing left to do and keeps its bytes.
  const auto again = run(dir.file("shard1"), {"--rank", "1", "--world-size", "2"});
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("0 scans to segment, 2 already done"), std::string::npos) << again.output;
  EXPECT_EQ(filesUnder(dir.file("shard1")), b);
  // A rank outside the world is a usage error.
  EXPECT_EQ(run(dir.file("bad"), {"--rank", "2", "--world-size", "2"}).exit_code, 2);
}
