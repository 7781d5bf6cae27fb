#pragma once
/// \file threads.h
/// How many threads "all cores" means.

namespace pcl_smac {

/// The cores this process may run on (its CPU affinity mask, so `taskset -c 1` gives 1),
/// at least 1; std::thread::hardware_concurrency() when the mask cannot be read.
int availableCores();

}  // namespace pcl_smac
