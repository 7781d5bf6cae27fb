#pragma once
/// \file street_furniture.h
/// What stands on the sidewalks and at junctions (private to the scene generator): street
/// lights, sign posts, traffic lights, avenue trees, bollards, clutter, bus shelters, and the
/// bicycles and motorcycles parked there.

#include "scene_layout.h"
#include "vegetation.h"

namespace pcl_smac::sim::detail {

class StreetFurniture : public ScenePart {
 public:
  StreetFurniture(SceneLayout& layout, Vegetation& vegetation) : ScenePart(layout), vegetation_(vegetation) {}

  /// Everything along the sidewalk of road `r` on `side` (none where another street crosses).
  void addAlongSidewalk(int r, int side);
  /// Traffic lights at the corners where the crossing streets meet the ego's street.
  void addJunctionSignals();
  /// A bin, box, bench or cabinet (other-object, some unlabeled) at c, off the carriageways.
  void addClutter(const V2& c, float yaw);

 private:
  /// Parked bicycles side by side at (s, lat) of `road`.
  void addBicycleRack(const Road& road, float s, float lat, int side);
  /// A bus shelter at the back of the sidewalk.
  void addShelter(const Road& road, float s, int side);

  Vegetation& vegetation_;
};

}  // namespace pcl_smac::sim::detail
