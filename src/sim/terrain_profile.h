#pragma once
/// \file terrain_profile.h
/// The shape of a scene's ground (private to the scene generator): hidden under the streets,
/// flat beside them, then a per-scene rise (flat, embankment or ditch) plus low hills.

#include <vector>

#include "pcl_smac/sim/road.h"

namespace pcl_smac::sim::detail {

struct TerrainProfile {
  float rise_start = 5;  ///< Metres from the nearest street corridor where the rise begins.
  float rise_grade = 0;  ///< Rise per metre beyond that (negative: a ditch).
  float rise_max = 0;    ///< Largest rise or fall, in metres.
  /// Three sine hills: amplitude, x and y frequency, phase.
  float hill_amp[3] = {}, hill_fx[3] = {}, hill_fy[3] = {}, hill_ph[3] = {};

  /// Ground height at (x, y) beside `roads` (under a street's corridor: below the streets).
  float height(const std::vector<Road>& roads, float x, float y) const;
};

}  // namespace pcl_smac::sim::detail
