#pragma once
/// \file streets.h
/// The street network and the ground (private to the scene generator): where the ego's
/// street and its crossing streets run, their lanes, parking strips, curbs, verges,
/// sidewalks and markings, and the terrain around them.

#include "scene_layout.h"

namespace pcl_smac::sim::detail {

/// How a kind of street's cross-section is drawn: the chance of two lanes per direction; per
/// side the chance and widest width of a parking strip, the narrowest sidewalk, and the chance
/// and width range of a verge.
struct CrossSectionOdds {
  double two_lanes;
  double parking_chance, parking_max;
  double sidewalk_min;
  double verge_chance, verge_min, verge_max;
};

class Streets : public ScenePart {
 public:
  /// `ego_travel`: metres the ego drives, by which the ego's street is made longer ahead.
  Streets(SceneLayout& layout, float ego_travel) : ScenePart(layout), ego_travel_(ego_travel) {}

  /// Draws the ego's street (scene.roads[0]), the ego's lane offset and the crossing streets.
  void layOutRoads();
  /// Draws the ground's profile (flat, embankment or ditch, and hills) into the layout.
  void drawTerrainProfile();
  /// The surfaces of road `r`: lanes, parking strips, curb faces, verges, sidewalks, lane
  /// markings and zebra crossings in front of the streets that cross it.
  void addRoadSurface(int r);
  /// The terrain height field under and around every street.
  void addTerrain();

 private:
  /// Draws a street's lanes, parking strips, sidewalks and verges.
  void drawCrossSection(Road& road, const CrossSectionOdds& odds);

  float ego_travel_;
};

}  // namespace pcl_smac::sim::detail
