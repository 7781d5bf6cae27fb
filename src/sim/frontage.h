#pragma once
/// \file frontage.h
/// What lines the streets behind their sidewalks (private to the scene generator): rows of
/// buildings with their front yards, green chunks, parking lots with their cars, yards with
/// sheds; fences, hedges and walls along the sidewalk's outer edge; the buildings or woods
/// that close each street's ends, and the town behind it all (backdrop.h).

#include "scene_layout.h"
#include "street_furniture.h"
#include "vegetation.h"

namespace pcl_smac::sim::detail {

class Frontage : public ScenePart {
 public:
  Frontage(SceneLayout& layout, Vegetation& vegetation, StreetFurniture& furniture)
      : ScenePart(layout), vegetation_(vegetation), furniture_(furniture) {}

  /// Chunks along `side` of road `r`, each a building row, green, parking lot or yard.
  void addSide(int r, int side);
  /// A block of buildings or a wood across the end of road `r` (its start, unless `at_end`),
  /// where a real street would end at a junction or bend.
  void addEndCap(int r, bool at_end);
  /// The backdrop behind every street, from its own stream of draws (seeded by the scene's
  /// seed), claiming only what the rest left free: the rest of the scene is the same without it.
  void addTownBehind();

 private:
  /// Buildings side by side between s0 and s1 behind a front area (paved, fenced, or planted
  /// with shrubs and trees), with bushes in the wider gaps.
  void buildingRow(int r, int side, float s0, float s1);
  /// A terraced street's side (SceneLayout::terraced): buildings wall to wall along the whole
  /// street at the back edge of the sidewalk, with a passage now and then.
  void terrace(int r, int side);
  /// One building between s0 and s1, `setback` metres behind the sidewalk.
  void building(const Road& road, int side, float s0, float s1, float setback);
  /// The street facade of a box building, in the building's local frame: width `w` along x,
  /// the facade plane at y = fy with outward normal (0, ny, 0), ground at local z = zb.
  struct FacadeGrid {
    float w, fy, ny, zb, height;
    int floors;
    float storey, col;  ///< floor height; spacing of the window columns
    bool shop;          ///< ground floor of shop windows (no sills there)
  };
  /// Relief on a facade (SceneParams::facade_relief): a plinth, string courses and a cornice,
  /// window sills, pilasters between the window columns, each present or not per building.
  void facadeRelief(const Eigen::Affine3f& pose, const FacadeGrid& grid, std::uint32_t wall);
  /// A fence, hedge or wall along the outer edge of the sidewalk, `depth` metres behind it.
  void boundary(const Road& road, int side, float s0, float s1, float depth);
  /// A low railing (SceneParams::low_fence_share) of one fence segment, 2 `half` long along
  /// local x: posts, a top rail, and rails, balusters or a mesh panel below it.
  void lowRailing(const Eigen::Affine3f& pose, float half, Rng& r);
  /// A green chunk: a shrub band or a boundary, trees and bushes, a far row of trees or a
  /// building, and sometimes clutter.
  void green(int r, int side, float s0, float s1);
  /// A lot of perpendicular cars; green where the lot would reach into a street.
  void parkingLot(int r, int side, float s0, float s1);
  /// A fenced yard of other-ground with a shed and clutter, a building at its back.
  void yard(int r, int side, float s0, float s1);

  Vegetation& vegetation_;
  StreetFurniture& furniture_;
};

}  // namespace pcl_smac::sim::detail
