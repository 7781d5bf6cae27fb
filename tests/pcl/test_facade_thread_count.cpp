// setNumberOfThreads(1) runs segment() on one thread; the default (0) uses every core the
// process may run on. Counted, not timed: the threads of this process whose CPU time grew
// during one segment() call, from the kernel's per-thread accounting.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "pcl_smac/core/io/data_paths.h"
#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/core/pipeline/threads.h"
#include "pcl_smac/facade_support.h"
#include "pcl_smac/smac_panoptic_segmentation.h"

namespace {

using Facade = pcl::SMACPanopticSegmentation<pcl::PointXYZI>;

/// CPU time of every thread of this process, nanoseconds, by thread id: the first field of
/// /proc/self/task/<tid>/schedstat, or utime + stime of its stat (clock ticks) without it.
std::map<std::string, std::uint64_t> threadCpuNs() {
  std::map<std::string, std::uint64_t> out;
  const std::uint64_t tick_ns = 1000000000ull / static_cast<std::uint64_t>(sysconf(_SC_CLK_TCK));
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task")) {
    const std::string tid = task.path().filename().string();
    std::ifstream schedstat(task.path() / "schedstat");
    std::uint64_t ns = 0;
    if (schedstat >> ns) {
      out[tid] = ns;
      continue;
    }
    std::ifstream stat(task.path() / "stat");
    std::string line;
    if (!std::getline(stat, line)) continue;  // the thread ended meanwhile
    std::istringstream fields(line.substr(line.rfind(')') + 2));  // after "pid (comm) "
    std::string field;
    std::uint64_t utime = 0, stime = 0;
    for (int i = 3; i <= 15 && fields >> field; ++i) {
      if (i == 14) utime = std::stoull(field);
      if (i == 15) stime = std::stoull(field);
    }
    out[tid] = (utime + stime) * tick_ns;
  }
  return out;
}

/// How many threads ran at least `min_ns` of CPU during one segment() call of `seg`
/// (after a warm-up call, which starts the thread pools).
int threadsUsedBySegment(Facade& seg, std::uint64_t min_ns) {
  pcl::PointCloud<pcl::PointXYZL> out;
  seg.segment(out);
  const auto before = threadCpuNs();
  seg.segment(out);
  const auto after = threadCpuNs();
  int used = 0;
  for (const auto& [tid, ns] : after) {
    const auto it = before.find(tid);
    if (ns - (it == before.end() ? 0 : it->second) >= min_ns) ++used;
  }
  return used;
}

pcl_smac::Cloud::Ptr bundledScan() {
  auto cloud = std::make_shared<pcl_smac::Cloud>();
  pcl_smac::readBin(pcl_smac::dataFile("samples/sim_hdl64.bin"), *cloud);
  return cloud;
}

}  // namespace

TEST(FacadeThreadCount, OneThreadRunsSegmentOnOneThreadTheDefaultOnEveryCore) {
  if (!pcl_smac::facadeHasNetwork() || pcl_smac::defaultModelPath().empty())
    GTEST_SKIP() << "this build has no network library or no shipped model";
  const auto cloud = bundledScan();
  // A thread counts when it ran 20 ms or more of the call: the network alone takes
  // hundreds of milliseconds of CPU on this scan, spread over its threads.
  constexpr std::uint64_t kMinNs = 20'000'000;
  Facade one;
  one.setInputCloud(cloud);
  one.setNumberOfThreads(1);
  EXPECT_EQ(threadsUsedBySegment(one, kMinNs), 1);

  Facade every;
  every.setInputCloud(cloud);
  const int cores = pcl_smac::availableCores();
  const int used = threadsUsedBySegment(every, kMinNs);
  EXPECT_GE(used, std::min(cores, 2)) << cores << " cores";
  // At most the network's pool and the KNN vote's, one thread per core each.
  EXPECT_LE(used, 2 * cores) << cores << " cores";

  // And one thread again on a facade after a default one: the count follows the setter.
  one.setNumberOfThreads(1);
  EXPECT_EQ(threadsUsedBySegment(one, kMinNs), 1);
}
