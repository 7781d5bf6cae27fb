#pragma once
/// \file pedestrians.h
/// Persons (private to the scene generator): alone or in groups on the sidewalks, on the
/// zebra crossings of the ego's street, and next to parked cars; standing, or walking along
/// their sidewalk or crossing as moving things.

#include "scene_layout.h"

namespace pcl_smac::sim::detail {

class Pedestrians : public ScenePart {
 public:
  explicit Pedestrians(SceneLayout& layout) : ScenePart(layout) {}

  /// Groups of persons on the sidewalk of road `r` on `side`, standing or walking along it.
  void addSidewalkGroups(int r, int side);
  /// Persons walking across the ego's street on the zebra crossings beside crossing street `r`.
  void addZebraCrossers(int r);
  /// A person at c facing `yaw` when its ground is free: standing (static mesh), or walking
  /// along road `r` at arc length s and lateral offset `lat` with `speed` (a moving thing).
  void placePerson(const V2& c, float yaw, int r, bool walking, float s, float lat, float speed = 0.0f);
};

}  // namespace pcl_smac::sim::detail
