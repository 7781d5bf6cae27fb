#pragma once
/// \file limits.h
/// Input size limits a user can set, with defaults that no real single LiDAR sweep
/// reaches but that stop a corrupt or hostile file from exhausting memory. See
/// docs/hardening.md for the reasons behind each default.

#include <cstddef>

namespace pcl_smac {

/// Limits applied by the scan readers (readBin, readPcd, readCloud, readLabels).
struct ScanLimits {
  /// Default maximum points per scan: 5 million, about 20x an Ouster OS1-128 sweep
  /// (262k points) and 40x a SemanticKITTI HDL-64E scan (~125k); docs/hardening.md gives the
  /// memory such a scan needs through the range projection.
  static constexpr std::size_t kDefaultMaxPoints = 5'000'000;
  /// Hard ceiling: point indices are int32 in the range image maps.
  static constexpr std::size_t kAbsoluteMaxPoints = 2'147'483'647;

  /// Scans (and label files) with more points than this are rejected before any point
  /// is read, with an error naming the file, its point count and the limit.
  std::size_t max_points = kDefaultMaxPoints;

  /// The defaults, with `max_points` taken from the environment variable
  /// PCL_SMAC_MAX_POINTS when it holds a positive integer (so every tool and library
  /// user can raise or lower it without a rebuild). Values above kAbsoluteMaxPoints are
  /// clamped to it.
  static ScanLimits defaults();
};

}  // namespace pcl_smac
