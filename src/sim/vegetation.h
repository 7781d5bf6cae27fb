#pragma once
/// \file vegetation.h
/// Trees, bushes and shrub bands (private to the scene generator). Each claims its ground in
/// the occupancy map and stays off the streets.

#include "scene_layout.h"

namespace pcl_smac::sim::detail {

class Vegetation : public ScenePart {
 public:
  explicit Vegetation(SceneLayout& layout) : ScenePart(layout) {}

  /// A tree (trunk and one or two irregular crowns) at c, when its ground is free; on the
  /// sidewalk (avenue trees) it stands at curb height, elsewhere on the ground and only off
  /// every street corridor.
  void addTree(const V2& c, bool on_sidewalk);
  /// A tree `depth` metres behind the sidewalk of `road` on `side`, at arc length s.
  void addTreeBehindSidewalk(const Road& road, int side, float s, float depth);
  /// A bush of about `size` metres radius at c, off the streets.
  void addBush(const V2& c, float size);
  /// A band of shrubs between depths d0 and d1 behind the sidewalk, from s0 to s1 with gaps:
  /// the dense low plants that line most residential streets.
  void addShrubBand(const Road& road, int side, float s0, float s1, float d0, float d1);
};

}  // namespace pcl_smac::sim::detail
