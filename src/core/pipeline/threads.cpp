#include "pcl_smac/core/pipeline/threads.h"

#include <sched.h>

#include <algorithm>
#include <thread>

namespace pcl_smac {

int availableCores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

}  // namespace pcl_smac
