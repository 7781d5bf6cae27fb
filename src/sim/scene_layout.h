#pragma once
/// \file scene_layout.h
/// What the parts of the scene generator share while one scene is built (private to the
/// generator): the stream of draws, the scene and its static mesh, the thing instance ids,
/// the occupancy map and the ground's profile. Every part draws from the one stream and
/// claims ground in the one map, in the order SceneBuilder calls them, so that the same seed
/// gives the same scene. No expression draws twice where C++ leaves the order open (the
/// arguments of one call, the operands of one operator): each draw is its own statement or
/// declarator, so every compiler draws in the same order.

#include <cstdint>

#include <Eigen/Geometry>

#include "pcl_smac/sim/mesh.h"
#include "pcl_smac/sim/random.h"
#include "pcl_smac/sim/road.h"
#include "pcl_smac/sim/scene.h"

#include "occupancy_map.h"
#include "terrain_profile.h"

namespace pcl_smac::sim::detail {

using V2 = Eigen::Vector2f;
using V3 = Eigen::Vector3f;
constexpr float kPi = 3.14159265f;

/// SemanticKITTI raw ids.
enum Raw : std::uint16_t {
  kUnlabeled = 0, kCar = 10, kBicycle = 11, kMotorcycle = 15, kTruck = 18, kOtherVehicle = 20, kPerson = 30, kBicyclist = 31,
  kMotorcyclist = 32, kRoad = 40, kParking = 44, kSidewalk = 48, kOtherGround = 49, kBuilding = 50, kFence = 51,
  kOtherStructure = 52, kLaneMarking = 60, kVegetation = 70, kTrunk = 71, kTerrain = 72, kPole = 80,
  kTrafficSign = 81, kOtherObject = 99, kMovingCar = 252, kMovingBicyclist = 253, kMovingPerson = 254,
  kMovingMotorcyclist = 255, kMovingBus = 257, kMovingTruck = 258, kMovingOtherVehicle = 259
};

/// The state of one scene under construction.
struct SceneLayout {
  SceneLayout(const SceneParams& scene_params, std::uint64_t scene_seed, Scene& built)
      : params(scene_params), seed(scene_seed), rng(scene_seed), scene(built), mesh(built.static_mesh) {
    constexpr std::uint64_t kTerracedStream = 0x7E4ACE;
    terraced = rng.fork(kTerracedStream).chance(params.terraced_street_share);
  }

  const SceneParams& params;
  std::uint64_t seed;
  Rng rng;
  Scene& scene;
  TriangleMesh& mesh;  ///< scene.static_mesh
  OccupancyMap occupied;
  TerrainProfile terrain;
  int next_instance = 1;
  /// The ego's street is a terraced street (SceneParams::terraced_street_share).
  bool terraced = false;
};

/// Base of the generator's parts: the shared layout under short names, and the draws and
/// placement queries that every part uses.
class ScenePart {
 protected:
  explicit ScenePart(SceneLayout& layout)
      : p_(layout.params), rng_(layout.rng), scene_(layout.scene), m_(layout.mesh), layout_(layout) {}

  /// Uniform in [a, b) from the scene's stream.
  float u(double a, double b) { return static_cast<float>(rng_.uniform(a, b)); }
  /// Registers the tag of a stuff surface (albedo clamped to [0.01, 1]), with the speckle
  /// of its class (SceneParams::stuffSpeckle).
  std::uint32_t stuff(std::uint16_t semantic, float albedo, float no_return = 0.0f, float transmission = 0.0f);
  /// Registers the tag of a vegetation surface: stuff(kVegetation, ...) whose returns scatter
  /// in depth by SceneParams::foliage_depth_scatter.
  std::uint32_t foliage(float albedo, float no_return = 0.0f, float transmission = 0.0f);
  /// Registers the tag of a grass surface (terrain) with SceneParams::grass_remission_speckle:
  /// its returns come from blades at many angles.
  std::uint32_t grass(float albedo);
  /// The next thing instance id; throws pcl_smac::Error past 65534.
  std::uint16_t newInstance();
  /// A car's paint albedo (dark or mid).
  float carAlbedo() { return rng_.chance(0.3) ? u(0.04, 0.12) : u(0.12, 0.35); }

  /// Claims `f` in the occupancy map when it is free; returns whether it did.
  bool reserve(const Footprint& f) { return layout_.occupied.tryClaim(f); }
  bool free(const Footprint& f) const { return layout_.occupied.isFree(f); }
  /// Claims `f` unchecked (after the caller's own checks).
  void occupy(const Footprint& f) { layout_.occupied.claim(f); }

  /// Inside the lanes or parking strips of any road other than `except`.
  bool inCarriage(const V2& q, int except, float margin) const;
  /// Inside the corridor (lanes, parking, sidewalks) of any road other than `except` (-1: all).
  bool inCorridor(const V2& q, int except, float margin) const;
  /// The footprint's corners and centre lie outside every street corridor (grown by `margin`).
  bool footprintClear(const Footprint& f, float margin) const;
  /// Pose at arc length s and lateral offset of a road, facing along it (plus `yaw_offset`).
  Eigen::Affine3f roadPose(const Road& road, float s, float lateral, float z, float yaw_offset = 0.0f) const;
  /// Height of the carriageway at q: the highest camber of the roads whose span covers q
  /// (0 off the driving lanes).
  float carriageZ(const V2& q) const;
  /// Ground height at q.
  float groundZ(const V2& q) const { return layout_.terrain.height(scene_.roads, q.x(), q.y()); }

  const SceneParams& p_;
  Rng& rng_;
  Scene& scene_;
  TriangleMesh& m_;
  SceneLayout& layout_;
};

}  // namespace pcl_smac::sim::detail
