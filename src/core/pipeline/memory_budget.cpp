#include "pcl_smac/core/pipeline/memory_budget.h"

#include <unistd.h>

#include <cstdio>

#include "pcl_smac/core/error.h"

namespace pcl_smac {
namespace {
std::string megabytes(std::size_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f MB", static_cast<double>(bytes) / (1024.0 * 1024.0));
  return buf;
}
}  // namespace

std::size_t physicalMemoryBytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return 0;
  return static_cast<std::size_t>(pages) * static_cast<std::size_t>(page);
}

std::size_t defaultBatchMemoryBytes() {
  const std::size_t physical = physicalMemoryBytes();
  return physical > 0 ? physical / 2 : std::size_t{1} << 30;
}

std::size_t fitBatchToMemory(std::size_t requested, std::size_t max_bytes,
                             const std::function<std::size_t(std::size_t)>& bytes_for_batch, const std::string& what) {
  if (requested == 0) throw Error("batch size must be at least 1");
  const std::size_t one = bytes_for_batch(1);
  if (one > max_bytes)
    throw Error(what + " needs about " + megabytes(one) + ", more than the memory limit of " + megabytes(max_bytes) +
                " (raise --max-memory-mb)");
  // Binary search for the largest batch that fits: bytes_for_batch grows with the batch.
  std::size_t lo = 1, hi = requested;
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo + 1) / 2;
    if (bytes_for_batch(mid) <= max_bytes) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

}  // namespace pcl_smac
