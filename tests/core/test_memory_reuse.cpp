// The malloc settings that let a forward pass reuse the memory of the previous one.
#include <cstdlib>
#include <cstring>

#include <sys/resource.h>

#include <gtest/gtest.h>

#include "pcl_smac/core/memory_reuse.h"

namespace {
long minorFaults() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_minflt;
}
}  // namespace

// Three activation-sized blocks (8 MiB: 16 channels at 64 x 2048), all freed, then allocated
// again, as one forward pass follows another, come back without faulting their pages in
// anew. With glibc's defaults the first is mapped afresh (above the 128 KiB mmap
// threshold) and the heap's top, 16 MiB free, is trimmed: 24,480 faults in 4 rounds (measured).
TEST(MemoryReuse, FreedActivationSizedBlocksAreReusedWithoutPageFaults) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__) || !defined(__GLIBC__)
  GTEST_SKIP() << "the sanitizers replace malloc; the settings are glibc's";
#else
  ASSERT_TRUE(pcl_smac::keepFreedMemoryForReuse());
  EXPECT_TRUE(pcl_smac::keepFreedMemoryForReuse());  // again: a no-op, still true
  constexpr std::size_t kBytes = 8u << 20;
  const auto round = [] {
    char* blocks[3];
    for (char*& b : blocks) {
      b = static_cast<char*>(std::malloc(kBytes));
      ASSERT_NE(b, nullptr);
      std::memset(b, 1, kBytes);
    }
    for (char* b : blocks) std::free(b);
  };
  round();  // the first time the heap grows and faults its pages in
  const long before = minorFaults();
  for (int i = 0; i < 4; ++i) round();
  EXPECT_LT(minorFaults() - before, 500) << "4 rounds of 3 x 2048 pages";
#endif
}
