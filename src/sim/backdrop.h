#pragma once
/// \file backdrop.h
/// The town behind the frontage: blocks of buildings and groves of tall trees 30-50 m off
/// each street, behind the first row of buildings, parks and yards. A real street is seldom
/// open to the sky behind its frontage; without them the upper beams leave the scene through
/// every gap between two buildings or over every park (private to the scene generator).

#include <cstdint>
#include <functional>

#include <Eigen/Core>

#include "pcl_smac/sim/mesh.h"
#include "pcl_smac/sim/road.h"

namespace pcl_smac::sim {

class Rng;

/// Where the backdrop may stand and what its surfaces are.
struct BackdropSite {
  /// Claims a footprint (centre, half extents along its local axes, yaw) when it is free of
  /// streets and of what already stands there; returns false and claims nothing otherwise.
  std::function<bool(const Eigen::Vector2f&, const Eigen::Vector2f&, float)> claim;
  /// Ground height at a point.
  std::function<float(const Eigen::Vector2f&)> ground;
  float near = 30.0f;             ///< Metres beyond the street's corridor where the backdrop starts.
  float far = 50.0f;              ///< ... and where the last of it starts.
  float vegetation_share = 0.35f;  ///< Share of groves among the backdrop's pieces.
  float foliage_depth_scatter = 0.0f;  ///< SurfaceTag::depth_scatter of the groves' crowns.
  float wall_speckle = 0.15f;          ///< SurfaceTag::speckle of the walls,
  float bark_speckle = 0.15f;          ///< of the trunks
  float foliage_speckle = 0.15f;       ///< and of the crowns.
};

/// Adds the backdrop of both sides of `road`, along its whole length, to `mesh`: pieces
/// 8-24 m long with gaps of 0.5-4 m, each a block of 2-6 storeys (raw id 50) or a grove of
/// trees 6-14 m tall with crowns that touch (trunks 71, crowns 70).
void addBackdrop(const Road& road, const BackdropSite& site, Rng& rng, TriangleMesh& mesh);

}  // namespace pcl_smac::sim
