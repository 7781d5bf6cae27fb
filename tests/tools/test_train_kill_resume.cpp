// smac_train killed with SIGKILL at a random moment and resumed reaches the same bytes as
// an uninterrupted run with the same seed (issue 7), on a tiny configuration (VLP-16
// images cropped to 64 columns, base width 4, 16 steps, one validation scan). The moment is
// drawn uniformly between the first checkpoint reaching the disk and the end of the run
// (so that there is something to resume) and printed; PCL_SMAC_KILL_AFTER_MS replays it.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "test_support.h"
#include "tools/tool_runner.h"

extern char** environ;

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

const std::string kTrain = std::string(PCL_SMAC_TOOLS_DIR) + "/smac_train";

std::vector<std::string> tinyRun(const std::string& out) {
  return {kTrain,   "--out",        out, "--steps",   "16",    "--batch",          "1", "--crop",
          "64",     "--scan-reuse", "2", "--sensor",  "vlp16", "--width",          "4", "--threads",
          "1",      "--seed",       "5", "--warmup",  "2",     "--checkpoint-every", "2", "--validate-every",
          "8",      "--val-scans",  "1", "--log-every", "3"};
}

/// log.csv without its last column (wall time, the one thing allowed to differ).
std::string logWithoutTime(const std::string& path) {
  std::ifstream in(path);
  std::string out, row;
  while (std::getline(in, row)) out += row.substr(0, row.rfind(',')) + "\n";
  return out;
}

/// Starts the command and returns its pid (stdout / stderr to /dev/null).
pid_t spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

/// Waits for `pid` while polling for `file`; returns the time `file` appeared (or the
/// end) and stores the wait status.
Clock::time_point waitNoting(pid_t pid, const std::string& file, int& status, Clock::time_point& end) {
  Clock::time_point seen{};
  bool have = false;
  for (;;) {
    if (!have && fs::exists(file)) seen = Clock::now(), have = true;
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid || r < 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  end = Clock::now();
  return have ? seen : end;
}

double ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

std::vector<std::string> withoutTool(std::vector<std::string> args) {
  args.erase(args.begin());
  return args;
}

}  // namespace

TEST(SmacTrainKillResume, SigkillAtARandomMomentThenResumeGivesTheUninterruptedBytes) {
  if (!fs::exists(kTrain)) GTEST_SKIP() << "smac_train is not built in this tree (" << kTrain << ")";
  pcl_smac_test::ScratchDir dir;
  // Both runs use the same --out path (the command is part of the model's provenance):
  // the uninterrupted run is moved aside once it finished.
  const std::string run = dir.file("run"), ref = dir.file("uninterrupted");

  const auto t0 = Clock::now();
  const pid_t ref_pid = spawn(tinyRun(run));
  ASSERT_GT(ref_pid, 0);
  int ref_status = 0;
  Clock::time_point ref_end;
  const auto ref_first_ckpt = waitNoting(ref_pid, run + "/checkpoint.ckpt", ref_status, ref_end);
  ASSERT_TRUE(WIFEXITED(ref_status) && WEXITSTATUS(ref_status) == 0)
      << "uninterrupted run failed: " << pcl_smac_test::runTool(kTrain, withoutTool(tinyRun(dir.file("again")))).output;
  ASSERT_TRUE(fs::exists(run + "/checkpoint.ckpt"));
  ASSERT_TRUE(fs::exists(run + "/final.smac"));
  ASSERT_TRUE(fs::exists(run + "/best.smac"));
  fs::rename(run, ref);
  const double first_ckpt_ms = ms(ref_first_ckpt - t0), span_ms = ms(ref_end - ref_first_ckpt);

  int kill_after_ms = 0;
  if (const char* fixed = std::getenv("PCL_SMAC_KILL_AFTER_MS")) {
    kill_after_ms = std::atoi(fixed);
  } else {
    std::mt19937 rng(std::random_device{}());
    kill_after_ms = std::uniform_int_distribution<int>(0, std::max(1, static_cast<int>(span_ms)))(rng);
  }
  std::printf("uninterrupted run: first checkpoint after %.0f ms, end %.0f ms later; SIGKILL %d ms after the "
              "first checkpoint (PCL_SMAC_KILL_AFTER_MS=%d replays it)\n",
              first_ckpt_ms, span_ms, kill_after_ms, kill_after_ms);

  const pid_t pid = spawn(tinyRun(run));
  ASSERT_GT(pid, 0);
  int status = 0;
  bool was_killed = false;
  for (;;) {  // wait for the first checkpoint (or the end)
    if (fs::exists(run + "/checkpoint.ckpt")) break;
    if (::waitpid(pid, &status, WNOHANG) == pid) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(kill_after_ms));
  if (::kill(pid, SIGKILL) == 0) {
    ::waitpid(pid, &status, 0);
    was_killed = WIFSIGNALED(status);
  }
  std::printf("the run was %s\n", was_killed ? "killed" : "already finished");

  ASSERT_TRUE(fs::exists(run + "/checkpoint.ckpt"));
  std::vector<std::string> again = withoutTool(tinyRun(run));
  again.push_back("--resume");
  const auto r2 = pcl_smac_test::runTool(kTrain, again);
  ASSERT_EQ(r2.exit_code, 0) << r2.output;
  EXPECT_NE(r2.output.find("resumed at step"), std::string::npos) << r2.output;

  for (const char* name : {"checkpoint.ckpt", "final.smac", "best.smac"}) {
    const std::string a = pcl_smac_test::fileBytes(ref + "/" + name), b = pcl_smac_test::fileBytes(run + "/" + name);
    EXPECT_FALSE(a.empty()) << name;
    EXPECT_TRUE(a == b) << name << " differs after SIGKILL " << kill_after_ms << " ms after the first checkpoint ("
                        << a.size() << " vs " << b.size() << " bytes)";
  }
  EXPECT_EQ(logWithoutTime(ref + "/log.csv"), logWithoutTime(run + "/log.csv")) << "training log differs";
}

// A resumed run of a finished run changes nothing and says so.
TEST(SmacTrainKillResume, ResumingAFinishedRunKeepsItsBytes) {
  if (!fs::exists(kTrain)) GTEST_SKIP() << "smac_train is not built in this tree (" << kTrain << ")";
  pcl_smac_test::ScratchDir dir;
  const std::string run = dir.file("run");
  std::vector<std::string> args = withoutTool(tinyRun(run));
  args[3] = "4";  // --steps 4
  const auto r = pcl_smac_test::runTool(kTrain, args);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string ckpt = pcl_smac_test::fileBytes(run + "/checkpoint.ckpt"), model = pcl_smac_test::fileBytes(run + "/final.smac");
  args.push_back("--resume");
  const auto r2 = pcl_smac_test::runTool(kTrain, args);
  ASSERT_EQ(r2.exit_code, 0) << r2.output;
  EXPECT_NE(r2.output.find("resumed at step 4"), std::string::npos) << r2.output;
  EXPECT_TRUE(ckpt == pcl_smac_test::fileBytes(run + "/checkpoint.ckpt"));
  EXPECT_TRUE(model == pcl_smac_test::fileBytes(run + "/final.smac"));
  // Each invocation is on record with the step it started from.
  const std::string history = pcl_smac_test::fileBytes(run + "/invocations.txt");
  EXPECT_EQ(history.find("from step 0: " + kTrain + " --out " + run + " --steps 4 "), 0u) << history;
  const auto second = history.find("\nfrom step 4: " + kTrain);
  ASSERT_NE(second, std::string::npos) << history;
  EXPECT_NE(history.find("--resume\n", second), std::string::npos) << history;
  EXPECT_EQ(std::count(history.begin(), history.end(), '\n'), 2) << history;
}
