#pragma once
/// \file memory_reuse.h
/// Memory for work that allocates and frees blocks of megabytes over and over: the network's
/// activations (a 16-channel 64 x 2048 activation is 8 MiB), the simulator's rays, meshes and
/// BVHs. glibc's malloc returns such blocks to the system when they are freed (mmap'ed
/// chunks, and the heap's top trimmed past its threshold), so every forward pass or scan
/// faults the same pages in again and the kernel zeroes them: page faults serialise the
/// threads of a pass and cost about a quarter of its time here (docs/network.md, "Memory reuse").

namespace pcl_smac {

/// Once per process: glibc's malloc serves blocks up to its largest mmap threshold
/// (32 MiB) from the heap and does not trim the heap's top below 1 GiB of free memory, so
/// freed activations are reused by the next pass. Process-wide and not undone (it is a
/// malloc setting); a no-op without glibc. Returns whether the settings were applied.
bool keepFreedMemoryForReuse();

}  // namespace pcl_smac
