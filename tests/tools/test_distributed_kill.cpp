// A rank of a 2-rank smac_train run killed with SIGKILL (docs/distributed.md): the other
// exits non-zero within 60 s with a message naming the lost rank, and the last checkpoint
// resumes the group. Once the victim is rank 1, once rank 0 (which holds the rendezvous).
#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "support/child_process.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace pcl_smac_test;
using Clock = std::chrono::steady_clock;

namespace {

const std::string kTrain = std::string(PCL_SMAC_TOOLS_DIR) + "/smac_train";

std::vector<std::string> rankRun(const std::string& out, int steps, int rank, int port) {
  return {kTrain, "--out", out, "--steps", std::to_string(steps), "--batch", "1", "--crop", "64", "--scan-reuse", "1",
          "--sensor", "vlp16", "--width", "4", "--threads", "1", "--seed", "3", "--warmup", "2",
          "--checkpoint-every", "2", "--val-scans", "0", "--log-every", "2", "--rank", std::to_string(rank),
          "--world-size", "2", "--dist-url", "tcp://127.0.0.1:" + std::to_string(port), "--dist-timeout", "20"};
}

std::string textOf(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// The step recorded in a checkpoint's header (-1 when it has none).
int checkpointStep(const std::string& path) {
  std::smatch m;
  const std::string text = textOf(path).substr(0, 200);
  const std::regex re("\nstep ([0-9]+)\n");
  return std::regex_search(text, m, re) ? std::stoi(m[1]) : -1;
}

void killOneRank(int victim) {
  ScratchDir dir;
  const std::string run = dir.file("run"), ckpt = run + "/checkpoint.ckpt";
  const int port = freeLoopbackPort();
  ASSERT_GT(port, 0);
  pid_t pid[2];
  for (int r = 0; r < 2; ++r) {
    pid[r] = spawnLogged(rankRun(run, 100000, r, port), dir.file("rank" + std::to_string(r) + ".log"));
    ASSERT_GT(pid[r], 0);
  }
  const auto start = Clock::now();
  while (checkpointStep(ckpt) < 4 && Clock::now() - start < std::chrono::minutes(3))
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_GE(checkpointStep(ckpt), 4) << textOf(dir.file("rank0.log"));
  ::kill(pid[victim], SIGKILL);
  const auto killed = Clock::now();
  EXPECT_EQ(waitFor(pid[victim], std::chrono::seconds(10)), 128 + SIGKILL);
  const int survivor = 1 - victim;
  const int code = waitFor(pid[survivor], std::chrono::seconds(90));
  const double seconds = std::chrono::duration<double>(Clock::now() - killed).count();
  const std::string log = textOf(dir.file("rank" + std::to_string(survivor) + ".log"));
  std::printf("rank %d killed; rank %d exited with %d after %.1f s\n", victim, survivor, code, seconds);
  EXPECT_GT(code, 0) << log;
  EXPECT_LT(seconds, 60.0);
  EXPECT_NE(log.find("error: distributed: rank " + std::to_string(victim) + " of 2 is lost"), std::string::npos)
      << log;

  // The last checkpoint is whole: the group resumes from it and finishes two steps later.
  const int step = checkpointStep(ckpt);
  ASSERT_GE(step, 4);
  const int port2 = freeLoopbackPort();
  for (int r = 0; r < 2; ++r) {
    auto args = rankRun(run, step + 2, r, port2);
    args.push_back("--resume");
    pid[r] = spawnLogged(args, dir.file("resume" + std::to_string(r) + ".log"));
  }
  for (int r = 0; r < 2; ++r)
    EXPECT_EQ(waitFor(pid[r], std::chrono::minutes(3)), 0) << textOf(dir.file("resume" + std::to_string(r) + ".log"));
  EXPECT_NE(textOf(dir.file("resume0.log")).find("resumed at step " + std::to_string(step)), std::string::npos)
      << textOf(dir.file("resume0.log"));
  EXPECT_EQ(checkpointStep(ckpt), step + 2);
  EXPECT_TRUE(fs::exists(run + "/final.smac"));
}

}  // namespace

TEST(DistributedKill, KillingRank1StopsRank0NamingIt) {
  if (!fs::exists(kTrain)) GTEST_SKIP() << "smac_train is not built in this tree (" << kTrain << ")";
  killOneRank(1);
}

TEST(DistributedKill, KillingRank0StopsRank1NamingIt) {
  if (!fs::exists(kTrain)) GTEST_SKIP() << "smac_train is not built in this tree (" << kTrain << ")";
  killOneRank(0);
}
