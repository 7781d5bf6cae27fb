// Data-parallel smac_train (docs/distributed.md): two processes of one thread on 127.0.0.1,
// each with batch B, train to the same weights as one process with batch 2B over the same
// scans; while they run, they listen on 127.0.0.1 only. A tiny configuration (VLP-16
// images cropped to 64 columns, base width 4, 20 steps).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pcl_smac/net/model_io.h"
#include "support/child_process.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace pcl_smac_test;

namespace {

const std::string kTrain = std::string(PCL_SMAC_TOOLS_DIR) + "/smac_train";

std::vector<std::string> tinyRun(const std::string& out, int batch) {
  return {kTrain, "--out", out, "--steps", "20", "--batch", std::to_string(batch), "--crop", "64", "--scan-reuse", "1",
          "--sensor", "vlp16", "--width", "4", "--threads", "1", "--seed", "5", "--warmup", "2",
          "--checkpoint-every", "20", "--val-scans", "0", "--log-every", "5", "--lr", "0.001", "--randomize", "0"};
}

std::vector<std::string> asRank(std::vector<std::string> args, int rank, int port) {
  for (const std::string& a : {std::string("--rank"), std::to_string(rank), std::string("--world-size"), std::string("2"),
                               std::string("--dist-url"), "tcp://127.0.0.1:" + std::to_string(port)})
    args.push_back(a);
  return args;
}

std::string textOf(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// Runs `args` as one process and returns its exit code.
int runAlone(const std::vector<std::string>& args, const std::string& log) {
  const pid_t pid = spawnLogged(args, log);
  return pid > 0 ? waitFor(pid, std::chrono::minutes(5)) : -3;
}

/// Largest |a - b| over the largest |b| of each parameter and buffer (floating point);
/// `overall`: |a - b| over |b| of all parameters together (Euclidean norms).
double worstRelativeDifference(pcl_smac::net::SmacNet& a, pcl_smac::net::SmacNet& b, std::string& worst_name,
                               double& overall) {
  double worst = 0, diff2 = 0, norm2 = 0;
  for (const auto& item : a->named_parameters()) {
    const torch::Tensor& v = b->named_parameters()[item.key()];
    diff2 += (item.value() - v).to(torch::kDouble).square().sum().item<double>();
    norm2 += v.to(torch::kDouble).square().sum().item<double>();
  }
  overall = std::sqrt(diff2 / std::max(norm2, 1e-300));
  const auto compare = [&](const torch::OrderedDict<std::string, torch::Tensor>& x,
                           const torch::OrderedDict<std::string, torch::Tensor>& y) {
    for (const auto& item : x) {
      const torch::Tensor& u = item.value();
      const torch::Tensor& v = y[item.key()];
      if (!u.is_floating_point()) {
        EXPECT_TRUE(torch::equal(u, v)) << item.key();
        continue;
      }
      const double scale = std::max(v.abs().max().item<double>(), 1e-12);
      const double d = (u - v).abs().max().item<double>() / scale;
      if (d > worst) worst = d, worst_name = item.key();
    }
  };
  compare(a->named_parameters(), b->named_parameters());
  compare(a->named_buffers(), b->named_buffers());
  return worst;
}

}  // namespace

TEST(DistributedTraining, TwoRanksOfBatchBGiveTheWeightsOfOneProcessWithBatch2B) {
  if (!fs::exists(kTrain)) GTEST_SKIP() << "smac_train is not built in this tree (" << kTrain << ")";
  ScratchDir dir;
  ASSERT_EQ(runAlone(tinyRun(dir.file("single"), 2), dir.file("single.log")), 0) << textOf(dir.file("single.log"));
  ASSERT_EQ(runAlone(tinyRun(dir.file("half"), 1), dir.file("half.log")), 0) << textOf(dir.file("half.log"));

  const int port = freeLoopbackPort();
  ASSERT_GT(port, 0);
  const pid_t r0 = spawnLogged(asRank(tinyRun(dir.file("group"), 1), 0, port), dir.file("rank0.log"));
  const pid_t r1 = spawnLogged(asRank(tinyRun(dir.file("group"), 1), 1, port), dir.file("rank1.log"));
  ASSERT_GT(r0, 0);
  ASSERT_GT(r1, 0);
  // Every listening socket of both ranks, polled while they run.
  std::set<std::string> listening;
  int s0 = -100, s1 = -100, status = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while ((s0 == -100 || s1 == -100) && std::chrono::steady_clock::now() < end) {
    for (const pid_t pid : {r0, r1})
      for (const auto& a : listeningAddresses(pid)) listening.insert(a);
    if (s0 == -100 && ::waitpid(r0, &status, WNOHANG) == r0) s0 = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
    if (s1 == -100 && ::waitpid(r1, &status, WNOHANG) == r1) s1 = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (s0 == -100) s0 = waitFor(r0, std::chrono::milliseconds(1));
  if (s1 == -100) s1 = waitFor(r1, std::chrono::milliseconds(1));
  ASSERT_EQ(s0, 0) << textOf(dir.file("rank0.log"));
  ASSERT_EQ(s1, 0) << textOf(dir.file("rank1.log"));
  EXPECT_NE(textOf(dir.file("rank1.log")).find("rank 1 of 2: trained to step 20"), std::string::npos)
      << textOf(dir.file("rank1.log"));

  // The rendezvous port was seen listening, and nothing listened beyond 127.0.0.1.
  EXPECT_TRUE(listening.count("127.0.0.1:" + std::to_string(port))) << "the rendezvous store was never seen listening";
  for (const auto& a : listening) EXPECT_EQ(a.rfind("127.0.0.1:", 0), 0u) << "a rank listened on " << a;

  auto single = pcl_smac::net::readModel(dir.file("single/final.smac"));
  auto group = pcl_smac::net::readModel(dir.file("group/final.smac"));
  auto half = pcl_smac::net::readModel(dir.file("half/final.smac"));
  std::string name;
  double overall = 0, far_overall = 0;
  const double d = worstRelativeDifference(group.net, single.net, name, overall);
  std::printf("2 ranks x batch 1 against 1 process x batch 2: largest relative difference of a tensor %.3g (%s), "
              "of all parameters %.3g\n", d, name.c_str(), overall);
  // Float32 rounding (the two runs sum in other orders) grows over the steps, most on the
  // BatchNorm biases, which start at 0 (docs/distributed.md).
  EXPECT_LE(d, 1e-3) << name;
  EXPECT_LE(overall, 1e-5);
  // The comparison can tell batches apart: one process with batch 1 is far from both.
  const double far = worstRelativeDifference(half.net, single.net, name, far_overall);
  std::printf("1 process x batch 1 against 1 process x batch 2: %.3g (%s), of all parameters %.3g\n", far, name.c_str(),
              far_overall);
  EXPECT_GT(far, 1e-2);
  EXPECT_GT(far_overall, 10 * overall);
  // Only rank 0 wrote the run.
  EXPECT_TRUE(fs::exists(dir.file("group/checkpoint.ckpt")));
  EXPECT_TRUE(fs::exists(dir.file("group/log.csv")));
}
