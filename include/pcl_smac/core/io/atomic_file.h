#pragma once
/// \file atomic_file.h
/// Atomic file replacement: data goes to a temporary file in the target's directory,
/// which is renamed over the target only when every byte was written and flushed.

#include <cstddef>
#include <functional>
#include <string>

namespace pcl_smac {

/// Writes `size` bytes to `path` atomically. Throws pcl_smac::Error naming the path
/// when the directory is not writable, the disk is full, or the rename fails; the
/// target is then untouched and no temporary file is left behind.
void writeFileAtomic(const std::string& path, const void* data, std::size_t size);

/// Calls `write_to(temporary_path)` and renames the result to `path`; the temporary is
/// removed when `write_to` throws or returns false. For writers that take a filename
/// (PCL's PCD and PNG writers).
void writeViaTemporary(const std::string& path,
                       const std::function<bool(const std::string& temporary_path)>& write_to);

}  // namespace pcl_smac
