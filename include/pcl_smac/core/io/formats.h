#pragma once
/// \file io.h
/// LiDAR scan and label formats: KITTI `.bin` scans, SemanticKITTI `.label` files, and
/// PCD through PCL's own reader and writer. Every writer is atomic: it writes to a
/// temporary name next to the target and renames it, so an interrupted or failed write
/// never leaves a partial file under the target name.

#include <cstdint>
#include <string>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "pcl_smac/core/cloud.h"
#include "pcl_smac/core/io/limits.h"

namespace pcl_smac {

/// Reads a KITTI `.bin` scan (float32 x, y, z, remission per point). The result is
/// unorganised (height 1). Throws pcl_smac::Error when the file is missing, unreadable,
/// its size is not a multiple of 16 bytes, or it holds more than `limits.max_points`
/// points (checked from the file size, before reading).
void readBin(const std::string& path, Cloud& cloud,
             const ScanLimits& limits = ScanLimits::defaults());
/// Writes a KITTI `.bin` scan atomically.
void writeBin(const std::string& path, const Cloud& cloud);

/// Reads a `.label` file (uint32 per point). When `expected_count` is given, a file
/// with a different number of labels is an error naming both counts. A file with more
/// than `limits.max_points` labels is rejected before reading.
std::vector<std::uint32_t> readLabels(const std::string& path,
                                      long long expected_count = -1,
                                      const ScanLimits& limits = ScanLimits::defaults());
/// readLabels() into a caller's vector, reusing its capacity: loops over many files
/// allocate once (fresh large allocations cost page faults on every file).
void readLabels(const std::string& path, std::vector<std::uint32_t>& labels,
                long long expected_count = -1, const ScanLimits& limits = ScanLimits::defaults());
/// Writes a `.label` file atomically.
void writeLabels(const std::string& path, const std::vector<std::uint32_t>& labels);

/// Joins xyz of a scan with its labels into a PointXYZL cloud (header and organisation
/// copied). Throws when the sizes differ.
void toLabelCloud(const Cloud& cloud, const std::vector<std::uint32_t>& labels,
                  LabelCloud& out);
/// The label field of a PointXYZL cloud, in point order.
std::vector<std::uint32_t> labelsOf(const LabelCloud& cloud);

/// Reads a PCD file as PointXYZI through PCL (ascii, binary and binary_compressed;
/// extra fields are ignored; organised clouds keep their width and height). The file
/// must have x, y and z; `intensity` is used when present, else `remission` or
/// `reflectivity`, else intensity is 0. Throws pcl_smac::Error otherwise, and when the
/// header declares more than `limits.max_points` points (checked before the data is read).
void readPcd(const std::string& path, Cloud& cloud,
             const ScanLimits& limits = ScanLimits::defaults());

/// PCD encodings of writePcd.
enum class PcdEncoding { Ascii, Binary, BinaryCompressed };

/// Writes a PCD file atomically through PCL. Instantiated for PointXYZI, PointXYZL and
/// PointXYZRGBL.
template <typename PointT>
void writePcd(const std::string& path, const pcl::PointCloud<PointT>& cloud,
              PcdEncoding encoding = PcdEncoding::BinaryCompressed);

/// Reads a scan by extension: `.bin` (KITTI) or `.pcd`.
void readCloud(const std::string& path, Cloud& cloud,
               const ScanLimits& limits = ScanLimits::defaults());

/// True when `a` and `b` name the same file (after resolving links), or the same path
/// when neither exists yet. Tools use it to refuse writing an output over an input.
bool samePath(const std::string& a, const std::string& b);

}  // namespace pcl_smac
