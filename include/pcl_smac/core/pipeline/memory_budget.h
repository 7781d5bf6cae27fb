#pragma once
/// \file memory_budget.h
/// Memory limits for batch work (batch inference in smac_infer): the machine's physical
/// memory, and the largest batch whose estimated peak fits a budget.

#include <cstddef>
#include <functional>
#include <string>

namespace pcl_smac {

/// Physical memory of the machine in bytes (sysconf), 0 when unknown.
std::size_t physicalMemoryBytes();

/// Default memory budget of batch inference: half the physical memory (1 GiB when the
/// physical memory is unknown).
std::size_t defaultBatchMemoryBytes();

/// The largest batch in [1, requested] whose `bytes_for_batch(b)` is at most `max_bytes`
/// (bytes_for_batch must grow with b). Throws pcl_smac::Error naming both figures, in MB,
/// and `what` (e.g. "one 64 x 2048 scan") when a batch of one does not fit.
std::size_t fitBatchToMemory(std::size_t requested, std::size_t max_bytes,
                             const std::function<std::size_t(std::size_t)>& bytes_for_batch,
                             const std::string& what = "one scan");

}  // namespace pcl_smac
