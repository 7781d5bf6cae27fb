#pragma once
/// \file vehicles.h
/// Vehicles on the streets (private to the scene generator): parallel-parked rows, road
/// users in the lanes (cars, trucks, buses, motorcyclists, bicyclists; parked or driving),
/// and cars queued on the crossing streets.

#include "pedestrians.h"
#include "scene_layout.h"

namespace pcl_smac::sim::detail {

class Vehicles : public ScenePart {
 public:
  Vehicles(SceneLayout& layout, Pedestrians& pedestrians) : ScenePart(layout), pedestrians_(pedestrians) {}

  /// Road users in the lanes of road `r`; those in the ego's lane drive on ahead or behind it.
  void addRoadUsers(int r);
  /// Cars, trucks and trailers in the parking strip of road `r` on `side`, some with a
  /// person by the door or in the gap to the next.
  void addParkedRow(int r, int side);
  /// Cars queued on crossing street `r` waiting to enter the ego's street.
  void addJunctionQueues(int r);

 private:
  Pedestrians& pedestrians_;
};

}  // namespace pcl_smac::sim::detail
