// The scene generator: SceneBuilder calls the parts of a scene in a fixed order, all drawing
// from one stream and claiming ground in one occupancy map (scene_layout.h), so that what is
// placed first keeps its ground and the same seed gives the same scene.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "pcl_smac/core/error.h"
#include "pcl_smac/sim/random.h"
#include "pcl_smac/sim/scene.h"

#include "frontage.h"
#include "pedestrians.h"
#include "scene_layout.h"
#include "street_furniture.h"
#include "streets.h"
#include "vegetation.h"
#include "vehicles.h"

namespace pcl_smac::sim {
namespace {

class SceneBuilder {
 public:
  SceneBuilder(const SceneParams& params, std::uint64_t seed, double ego_speed, double ego_travel, Scene& scene)
      : layout_(params, seed, scene),
        streets_(layout_, static_cast<float>(ego_travel)),
        vegetation_(layout_),
        furniture_(layout_, vegetation_),
        frontage_(layout_, vegetation_, furniture_),
        pedestrians_(layout_),
        vehicles_(layout_, pedestrians_) {
    scene.ego_speed = static_cast<float>(ego_speed);
  }

  void build() {
    const std::vector<Road>& roads = layout_.scene.roads;
    layout_.mesh.reserve(120000, 60000);
    streets_.layOutRoads();
    streets_.drawTerrainProfile();
    for (int r = 0; r < static_cast<int>(roads.size()); ++r) streets_.addRoadSurface(r);
    streets_.addTerrain();
    for (int r = 0; r < static_cast<int>(roads.size()); ++r) {
      for (int side = 0; side < 2; ++side) {
        frontage_.addSide(r, side);
        furniture_.addAlongSidewalk(r, side);
      }
      for (bool at_end : {false, true}) frontage_.addEndCap(r, at_end);
    }
    furniture_.addJunctionSignals();
    for (int r = 0; r < static_cast<int>(roads.size()); ++r) {
      for (int side = 0; side < 2; ++side) vehicles_.addParkedRow(r, side);
      vehicles_.addRoadUsers(r);
      for (int side = 0; side < 2; ++side) pedestrians_.addSidewalkGroups(r, side);
    }
    for (int r = 1; r < static_cast<int>(roads.size()); ++r) {
      vehicles_.addJunctionQueues(r);
      pedestrians_.addZebraCrossers(r);
    }
    if (layout_.params.backdrop) frontage_.addTownBehind();
    layout_.scene.thing_count = layout_.next_instance - 1;
  }

 private:
  detail::SceneLayout layout_;
  detail::Streets streets_;
  detail::Vegetation vegetation_;
  detail::StreetFurniture furniture_;
  detail::Frontage frontage_;
  detail::Pedestrians pedestrians_;
  detail::Vehicles vehicles_;
};

}  // namespace

void SceneParams::validate() const {
  auto check = [](bool ok, const std::string& what) {
    if (!ok) throw Error("simulator scene parameter " + what);
  };
  check(thing_density >= 0.0 && thing_density <= 10.0, "thing_density must be in [0, 10]");
  check(crowdedness >= 0.0 && crowdedness <= 1.0, "crowdedness must be in [0, 1]");
  check(vegetation >= 0.0 && vegetation <= 1.0, "vegetation must be in [0, 1]");
  check(moving_share >= 0.0 && moving_share <= 1.0, "moving_share must be in [0, 1]");
  check(intersection_probability >= 0.0 && intersection_probability <= 1.0, "intersection_probability must be in [0, 1]");
  check(curve_probability >= 0.0 && curve_probability <= 1.0, "curve_probability must be in [0, 1]");
  check(marked_parking_share >= 0.0 && marked_parking_share <= 1.0, "marked_parking_share must be in [0, 1]");
  check(terraced_street_share >= 0.0 && terraced_street_share <= 1.0, "terraced_street_share must be in [0, 1]");
  check(low_fence_share >= 0.0 && low_fence_share <= 1.0, "low_fence_share must be in [0, 1]");
  check(road_crossfall >= 0.0 && road_crossfall <= 0.08, "road_crossfall must be in [0, 0.08]");
  check(curb_height_min >= 0.0 && curb_height_min <= 0.16, "curb_height_min must be in [0, 0.16]");
  check(foliage_depth_scatter >= 0.0 && foliage_depth_scatter <= 1.0, "foliage_depth_scatter must be in [0, 1] metres");
  check(grass_height_scatter >= 0.0 && grass_height_scatter <= 0.2, "grass_height_scatter must be in [0, 0.2] metres");
  check(grass_bump_height >= 0.0 && grass_bump_height <= 0.2, "grass_bump_height must be in [0, 0.2] metres");
  check(grass_bump_scale >= 0.05 && grass_bump_scale <= 10.0, "grass_bump_scale must be in [0.05, 10] metres");
  check(facade_bump_height >= 0.0 && facade_bump_height <= 0.2, "facade_bump_height must be in [0, 0.2] metres");
  check(facade_bump_scale >= 0.05 && facade_bump_scale <= 10.0, "facade_bump_scale must be in [0.05, 10] metres");
  check(stuff_remission_texture >= 0.0 && stuff_remission_texture <= 1.0, "stuff_remission_texture must be in [0, 1]");
  check(stuff_remission_texture_scale >= 0.1 && stuff_remission_texture_scale <= 100.0,
        "stuff_remission_texture_scale must be in [0.1, 100] metres");
  check(stuff_remission_speckle >= 0.0 && stuff_remission_speckle <= 1.0, "stuff_remission_speckle must be in [0, 1]");
  check(foliage_remission_speckle >= 0.0 && foliage_remission_speckle <= 1.0, "foliage_remission_speckle must be in [0, 1]");
  check(grass_remission_speckle >= 0.0 && grass_remission_speckle <= 1.0, "grass_remission_speckle must be in [0, 1]");
  check(facade_remission_speckle >= 0.0 && facade_remission_speckle <= 1.0, "facade_remission_speckle must be in [0, 1]");
  check(fence_remission_speckle >= 0.0 && fence_remission_speckle <= 1.0, "fence_remission_speckle must be in [0, 1]");
  check(bark_remission_speckle >= 0.0 && bark_remission_speckle <= 1.0, "bark_remission_speckle must be in [0, 1]");
  check(pole_remission_speckle >= 0.0 && pole_remission_speckle <= 1.0, "pole_remission_speckle must be in [0, 1]");
  // One-sided ranges: a negative value means "the road's", but -inf is no number a scene file
  // can hold (it would be written as "-inf", which YAML does not read back).
  check(std::isfinite(sidewalk_remission_speckle) && sidewalk_remission_speckle <= 1.0,
        "sidewalk_remission_speckle must be a finite number at most 1 (negative: the road's)");
  check(std::isfinite(parking_remission_speckle) && parking_remission_speckle <= 1.0,
        "parking_remission_speckle must be a finite number at most 1 (negative: the road's)");
  check(vehicle_remission_speckle >= 0.0 && vehicle_remission_speckle <= 1.0, "vehicle_remission_speckle must be in [0, 1]");
  check(cycle_remission_speckle >= 0.0 && cycle_remission_speckle <= 1.0, "cycle_remission_speckle must be in [0, 1]");
  check(person_remission_speckle >= 0.0 && person_remission_speckle <= 1.0, "person_remission_speckle must be in [0, 1]");
  check(remission_speckle_scale >= 0.0 && remission_speckle_scale <= 2.0, "remission_speckle_scale must be in [0, 2]");
  check(extent >= 20.0 && extent <= 1000.0, "extent must be in [20, 1000] metres");
}

double SceneParams::thingSpeckle(std::uint16_t semantic) const {
  using namespace detail;
  switch (semantic) {
    case kPerson: case kBicyclist: case kMotorcyclist: case kMovingPerson: case kMovingBicyclist:
    case kMovingMotorcyclist:
      return person_remission_speckle;
    case kBicycle: case kMotorcycle:
      return cycle_remission_speckle;
    default:
      return vehicle_remission_speckle;
  }
}

double SceneParams::stuffSpeckle(std::uint16_t semantic) const {
  using namespace detail;
  if (semantic == kBuilding) return facade_remission_speckle;
  if (semantic == kFence) return fence_remission_speckle;
  if (semantic == kTrunk) return bark_remission_speckle;
  if (semantic == kPole) return pole_remission_speckle;
  if (semantic == kSidewalk && sidewalk_remission_speckle >= 0.0) return sidewalk_remission_speckle;
  if (semantic == kParking && parking_remission_speckle >= 0.0) return parking_remission_speckle;
  return stuff_remission_speckle;
}

Eigen::Affine3f MovingThing::poseAt(const std::vector<Road>& roads, double t) const {
  const Road& path = roads[static_cast<std::size_t>(road)];
  const float st = s + static_cast<float>(speed * t);
  const Eigen::Vector2f q = path.point(st, lateral);
  return poseXYZYaw(q.x(), q.y(), path.surfaceZ(lateral), path.headingAt(st));
}

Eigen::Affine3f Scene::egoPoseAt(double t) const {
  const Road& road = roads.front();
  const float s = static_cast<float>(ego_speed * t);
  const Eigen::Vector2f q = road.point(s, ego_lateral);
  return poseXYZYaw(q.x(), q.y(), road.surfaceZ(ego_lateral), road.headingAt(s));
}

Scene generateScene(const SceneParams& params, std::uint64_t seed, double ego_speed, double ego_travel) {
  params.validate();
  Scene scene;
  SceneBuilder(params, seed, ego_speed, ego_travel, scene).build();
  const auto speckle_things = [&params](SurfaceTag& t) {
    if (t.instance != 0) t.speckle = static_cast<float>(params.thingSpeckle(t.semantic));
  };
  scene.static_mesh.editTags(speckle_things);
  if (params.facade_bump_height > 0.0)
    scene.static_mesh.editTags([&params](SurfaceTag& t) {
      if (t.instance == 0 && t.semantic == detail::kBuilding) {
        t.bump_height = static_cast<float>(params.facade_bump_height);
        t.bump_scale = static_cast<float>(params.facade_bump_scale);
      }
    });
  for (MovingThing& thing : scene.moving) thing.mesh.editTags(speckle_things);
  if (params.remission_speckle_scale != 1.0) {
    const auto scale = [&params](SurfaceTag& t) { t.speckle *= static_cast<float>(params.remission_speckle_scale); };
    scene.static_mesh.editTags(scale);
    for (MovingThing& thing : scene.moving) thing.mesh.editTags(scale);
  }
  scene.stuff_texture = static_cast<float>(params.stuff_remission_texture);
  scene.stuff_texture_scale = static_cast<float>(params.stuff_remission_texture_scale);
  scene.texture_seed = mix64(seed ^ 0x7E47A5EDull);
  scene.bump_seed = mix64(seed ^ 0xB0B5F1E1Dull);
  return scene;
}

}  // namespace pcl_smac::sim
