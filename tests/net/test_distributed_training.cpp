// Data-parallel smac_train (docs/distributed.md): two processes of one thread on 127.0.0.1,
// each with batch B, train to the same weights as one process with batch 2B over the same
// scans (in float32 up to its rounding, in float64 on every tensor); while they run, they
// listen on 127.0.0.1 only. A tiny configuration (VLP-16 images cropped to 64 columns, base
// width 4, 20 steps).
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

std::vector<std::string> tinyRun(const std::string& out, int batch, const std::string& precision = "float32") {
  return {kTrain, "--out", out, "--steps", "20", "--batch", std::to_string(batch), "--crop", "64", "--scan-reuse", "1",
          "--sensor", "vlp16", "--width", "4", "--threads", "1", "--seed", "5", "--warmup", "2",
          "--checkpoint-every", "20", "--val-scans", "0", "--log-every", "5", "--lr", "0.001", "--randomize", "0",
          "--precision", precision};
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

struct GroupRun {
  int port = 0;                        ///< the rendezvous port
  int status0 = -100, status1 = -100;  ///< exit codes of ranks 0 and 1
  std::set<std::string> listening;     ///< every listening socket of both, polled while they ran
};

/// Runs `args` as ranks 0 and 1 of a group on 127.0.0.1 (logs DIR/NAME_rank0.log, _rank1.log).
GroupRun runGroup(const std::vector<std::string>& args, const ScratchDir& dir, const std::string& name) {
  GroupRun g;
  g.port = freeLoopbackPort();
  EXPECT_GT(g.port, 0);
  const pid_t r0 = spawnLogged(asRank(args, 0, g.port), dir.file(name + "_rank0.log"));
  const pid_t r1 = spawnLogged(asRank(args, 1, g.port), dir.file(name + "_rank1.log"));
  EXPECT_GT(r0, 0);
  EXPECT_GT(r1, 0);
  if (r0 <= 0 || r1 <= 0) return g;
  int status = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while ((g.status0 == -100 || g.status1 == -100) && std::chrono::steady_clock::now() < end) {
    for (const pid_t pid : {r0, r1})
      for (const auto& a : listeningAddresses(pid)) g.listening.insert(a);
    if (g.status0 == -100 && ::waitpid(r0, &status, WNOHANG) == r0)
      g.status0 = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (g.status1 == -100 && ::waitpid(r1, &status, WNOHANG) == r1)
      g.status1 = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (g.status0 == -100) g.status0 = waitFor(r0, std::chrono::milliseconds(1));
  if (g.status1 == -100) g.status1 = waitFor(r1, std::chrono::milliseconds(1));
  return g;
}

/// Largest |a - b| over the largest |b| of each parameter and buffer (floating point);
/// `overall`: |a - b| over |b| of all parameters together (Euclidean norms).
double worstRelativeDifference(pcl_smac::net::SmacNet& a, pcl_smac::net::SmacNet& b, std::string& worst_name,
                               double& overall) {
  double worst = 0, diff2 = 0, norm2 = 0;
  // Held for the loop: operator[] returns a reference into the dict, which must outlive it.
  const auto b_parameters = b->named_parameters();
  for (const auto& item : a->named_parameters()) {
    const torch::Tensor& v = b_parameters[item.key()];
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

/// The tiny training in `precision` three ways: 1 process x batch 2 (the reference),
/// 1 process x batch 1 (the control) and 2 ranks x batch 1; the differences of the last two
/// from the reference, read from their final.smac files (printed too).
struct ThreeWays {
  bool ran = false;  ///< every run exited 0
  GroupRun group_run;
  double group = 0, group_overall = 0, control = 0, control_overall = 0;
  std::string group_tensor, control_tensor;  ///< the tensors of the largest differences
};

ThreeWays trainThreeWays(const ScratchDir& dir, const std::string& precision) {
  ThreeWays t;
  for (const auto& [name, batch] : {std::pair<std::string, int>{"single", 2}, {"half", 1}}) {
    const int status = runAlone(tinyRun(dir.file(name), batch, precision), dir.file(name + ".log"));
    EXPECT_EQ(status, 0) << textOf(dir.file(name + ".log"));
    if (status != 0) return t;
  }
  t.group_run = runGroup(tinyRun(dir.file("group"), 1, precision), dir, "group");
  EXPECT_EQ(t.group_run.status0, 0) << textOf(dir.file("group_rank0.log"));
  EXPECT_EQ(t.group_run.status1, 0) << textOf(dir.file("group_rank1.log"));
  if (t.group_run.status0 != 0 || t.group_run.status1 != 0) return t;
  auto single = pcl_smac::net::readModel(dir.file("single/final.smac"));
  auto group = pcl_smac::net::readModel(dir.file("group/final.smac"));
  auto half = pcl_smac::net::readModel(dir.file("half/final.smac"));
  t.group = worstRelativeDifference(group.net, single.net, t.group_tensor, t.group_overall);
  t.control = worstRelativeDifference(half.net, single.net, t.control_tensor, t.control_overall);
  std::printf("%s: 2 ranks x batch 1 against 1 process x batch 2: largest relative difference of a tensor %.3g (%s), "
              "of all parameters %.3g\n", precision.c_str(), t.group, t.group_tensor.c_str(), t.group_overall);
  std::printf("%s: 1 process x batch 1 against 1 process x batch 2: %.3g (%s), of all parameters %.3g\n",
              precision.c_str(), t.control, t.control_tensor.c_str(), t.control_overall);
  t.ran = true;
  return t;
}

}  // namespace

TEST(DistributedTraining, TwoRanksOfBatchBGiveTheWeightsOfOneProcessWithBatch2B) {
  if (!fs::exists(kTrain)) GTEST_SKIP() << "smac_train is not built in this tree (" << kTrain << ")";
  ScratchDir dir;
  const ThreeWays t = trainThreeWays(dir, "float32");
  ASSERT_TRUE(t.ran);
  EXPECT_NE(textOf(dir.file("group_rank1.log")).find("rank 1 of 2: trained to step 20"), std::string::npos)
      << textOf(dir.file("group_rank1.log"));
  // The rendezvous port was seen listening, and nothing listened beyond 127.0.0.1.
  EXPECT_TRUE(t.group_run.listening.count("127.0.0.1:" + std::to_string(t.group_run.port)))
      << "the rendezvous store was never seen listening";
  for (const auto& a : t.group_run.listening) EXPECT_EQ(a.rfind("127.0.0.1:", 0), 0u) << "a rank listened on " << a;
  // Float32 rounding (the two runs sum in other orders) grows over the steps, and once it
  // moves a thing point across a BEV cell boundary SMA's cells differ outright, so a single
  // tensor can drift (docs/distributed.md); the weights as a whole stay close. In float64
  // the next test holds every tensor to 1e-5.
  EXPECT_LE(t.group_overall, 1e-3) << "worst tensor " << t.group << " (" << t.group_tensor << ")";
  // The comparison can tell batches apart: one process with batch 1 is far from both.
  EXPECT_GT(t.control, 1e-2);
  EXPECT_GT(t.control_overall, 10 * t.group_overall);
  // Only rank 0 wrote the run.
  EXPECT_TRUE(fs::exists(dir.file("group/checkpoint.ckpt")));
  EXPECT_TRUE(fs::exists(dir.file("group/log.csv")));
}

// The same runs trained in float64: rounding no longer hides the algorithm, and every
// parameter and buffer agrees to 1e-5 (read from the float32 model files).
TEST(DistributedTraining, InFloat64TwoRanksOfBatchBGiveEveryTensorOfOneProcessWithBatch2B) {
  if (!fs::exists(kTrain)) GTEST_SKIP() << "smac_train is not built in this tree (" << kTrain << ")";
  ScratchDir dir;
  const ThreeWays t = trainThreeWays(dir, "float64");
  ASSERT_TRUE(t.ran);
  EXPECT_LE(t.group, 1e-5) << t.group_tensor;
  EXPECT_LE(t.group_overall, 1e-5);
  EXPECT_GT(t.control, 1e-2);
  EXPECT_GT(t.control_overall, 10 * t.group_overall);
}
