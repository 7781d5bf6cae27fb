// glibc malloc settings for large, short-lived blocks (see memory_reuse.h).
#include "pcl_smac/core/memory_reuse.h"

#include <cstdlib>  // defines __GLIBC__ (through <features.h>) on glibc systems

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace pcl_smac {

bool keepFreedMemoryForReuse() {
#if defined(__GLIBC__)
  // A static's initialiser runs once even with several threads constructing backends.
  static const bool applied = mallopt(M_MMAP_THRESHOLD, 32 << 20) == 1 && mallopt(M_TRIM_THRESHOLD, 1 << 30) == 1;
  return applied;
#else
  return false;
#endif
}

}  // namespace pcl_smac
