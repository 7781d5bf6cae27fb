#pragma once
/// \file read_file.h
/// Reading a whole file into memory, with the error every tool and loader gives.

#include <string>

namespace pcl_smac {

/// The bytes of the file at `path`. Throws pcl_smac::Error naming the path ("cannot open
/// the <what>" or "cannot read the <what>") when it cannot be opened or read to its end.
std::string readWholeFile(const std::string& path, const std::string& what = "file");

}  // namespace pcl_smac
