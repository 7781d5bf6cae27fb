#pragma once
/// \file scene.h
/// The procedural urban scene: streets (straight or curved, with intersections), lanes and
/// markings, parking strips and lots, curbs and sidewalks, terrain with slopes, buildings,
/// fences and walls, trees, hedges, bushes, poles and signs, clutter, and the things
/// (parked and moving vehicles, bicycles, motorcycles, persons, riders) that the panoptic
/// network must separate. Static geometry is one mesh; moving things keep their own mesh
/// and follow a lane or sidewalk at constant speed.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "pcl_smac/sim/mesh.h"
#include "pcl_smac/sim/road.h"

namespace pcl_smac::sim {

/// Knobs of the scene model. Defaults are tuned so that simulated HDL-64E scans match the
/// statistics of real SemanticKITTI scans (docs/simulator.md). A new knob also goes into the
/// table of scene files (src/sim/scene_file.cpp).
struct SceneParams {
  double thing_density = 1.0;          ///< Scales the number of things (0 = empty streets).
  double crowdedness = 0.6;            ///< 0..1: tighter parked rows, bigger groups, more people near cars.
  double vegetation = 0.65;             ///< 0..1: share of green frontage (parks, trees) versus buildings.
  double moving_share = 0.35;          ///< Fraction of road users and pedestrians that move.
  double intersection_probability = 0.45;  ///< Chance of a crossing street near the ego.
  double curve_probability = 0.3;      ///< Chance that the ego's street is curved.
  double extent = 110.0;               ///< Metres of street generated on each side of the ego.
  /// Blocks and groves 30-50 m behind the frontage of every street (the town behind the first
  /// row), added last: without it the rest of the scene is the same.
  bool backdrop = true;
  /// Street facades of box buildings carry relief (plinths, string courses, cornices, window
  /// sills, pilasters), from their own draws: without it the rest of the scene is the same.
  bool facade_relief = true;
  /// Share of parallel-parking strips that are marked and surfaced as parking (labelled
  /// parking, with an edge line where the street has them); the others are the street's own
  /// asphalt, labelled road, as most kerbside parking in SemanticKITTI is. Drawn from their own
  /// stream: the geometry and every other draw of the scene stay the same (1 = all marked).
  double marked_parking_share = 0.3;
  /// Chance that the ego's street is a terraced street: narrow sidewalks (1.5-2.5 m, no verge)
  /// with an unbroken row of facades at their back edge on both sides, as in old town centres.
  /// Drawn from its own stream, so the other scenes are the same (0 = never).
  double terraced_street_share = 0.3;
  /// Camber of the streets: each street's driving lanes fall from the centreline to their
  /// outer edges with a crossfall drawn in [0.3, 1] times this (the crown at most 0.12 m;
  /// things on the lanes stand on it), from its own stream; 0 = flat streets (with
  /// curb_height_min 0.10, the scenes before). Real roads are cambered for drainage, so the road under a real scan is not one
  /// plane at a fixed height below the sensor.
  double road_crossfall = 0.025;
  /// Lowest curb height in metres (curbs are drawn in [curb_height_min, 0.16]); 0.10 gives
  /// the scenes before. Real sidewalks stand lower above the road than the simulated ones did.
  double curb_height_min = 0.06;
  /// Share of fences that are low railings (0.5-1.1 m: posts, a top rail, and rails,
  /// balusters or a mesh panel below it) instead of fence panels 0.9-2 m tall: the fences
  /// of the labelled real frames are mostly below 1 m. Drawn from its own stream, so the rest
  /// of the scene is the same (0 = panels only, the scenes before).
  double low_fence_share = 0.9;
  /// Mean depth in metres (exponentially distributed) behind a vegetation surface at which its
  /// returns come back (SurfaceTag::depth_scatter): real foliage is rougher than a blob's
  /// surface. Per-ray draws, so 0 gives the same scan without it.
  double foliage_depth_scatter = 0.1;
  /// Mean depth in metres (exponentially distributed, along the surface normal) below a grass
  /// surface (terrain, verges) at which its returns come back (SurfaceTag::height_scatter):
  /// real terrain is rougher than the smooth height field, where the simulated terrain is as
  /// smooth as a sidewalk. Per-ray draws, so 0 (the default: see docs/simulator.md, "Measured:
  /// grass roughness") gives the same scan without it.
  double grass_height_scatter = 0.0;
  /// Standard deviation in metres of a smooth height field over grass surfaces (terrain,
  /// verges; SurfaceTag::bump_height), with lattice spacing `grass_bump_scale`, fixed per
  /// scene: real terrain is bumpy at the scale of a few neighbouring returns, where the
  /// simulated height field is as smooth as a sidewalk. 0 gives the same scan without it.
  double grass_bump_height = 0.05;
  double grass_bump_scale = 1.0;  ///< Metres between the bump field's lattice nodes.
  /// The same over the walls of buildings (50), along their normals: real facades are rough
  /// at the scale of a few returns (joints, reveals, render), where the simulated walls are
  /// planes. 0 gives the same scan without it.
  double facade_bump_height = 0.05;
  double facade_bump_scale = 0.3;  ///< Metres between the facade field's lattice nodes.
  /// Strength (relative standard deviation) of the slow reflectivity variation over stuff
  /// surfaces (ground, facades, vegetation, poles): a smooth random field over world space
  /// with lattice spacing `stuff_remission_texture_scale`, fixed per scene, so that
  /// neighbouring returns are alike as on real surfaces. 0 = none.
  double stuff_remission_texture = 0.14;
  double stuff_remission_texture_scale = 2.0;  ///< Metres between the field's lattice nodes.
  /// Per-return relative remission noise (SurfaceTag::speckle) of stuff surfaces by kind
  /// (things keep 0.15): ground and the stuff not named below; vegetation and grass, whose
  /// returns come from leaves and blades at many angles; facades (joints, windows, signs);
  /// fences (slats, mesh, posts); bark; poles. Fitted to the real neighbour correlation along
  /// a laser at 1024 columns, the network's image (docs/simulator.md). With all 0.15 and no
  /// texture the scans are those before the texture.
  double stuff_remission_speckle = 0.086;
  double foliage_remission_speckle = 0.230;
  double grass_remission_speckle = 0.247;
  double facade_remission_speckle = 0.108;
  double fence_remission_speckle = 0.329;
  double bark_remission_speckle = 0.234;
  double pole_remission_speckle = 0.198;
  /// Sidewalks and parking, which real scans show rougher than the road (paving, gravel, oil);
  /// negative: stuff_remission_speckle, as the road.
  double sidewalk_remission_speckle = 0.118;
  double parking_remission_speckle = 0.153;
  /// Per-return relative remission noise of the things by kind: cars, trucks and other
  /// vehicles; bicycles and motorcycles; persons and riders (clothes, limbs, hair). With all
  /// 0.15 the things are those before.
  double vehicle_remission_speckle = 0.156;
  double cycle_remission_speckle = 0.22;
  double person_remission_speckle = 0.31;
  /// Scales every surface's per-return remission noise above (stuff and things). 1 gives the
  /// scans of the knobs as set.
  double remission_speckle_scale = 1.0;
  /// The speckle of a thing of raw class `semantic` (moving ids included).
  double thingSpeckle(std::uint16_t semantic) const;
  /// The speckle of a stuff surface of class `semantic` that is not foliage or grass:
  /// facade, fence, bark, pole, sidewalk or parking for those classes (the last two falling
  /// back to stuff_remission_speckle when negative), else stuff_remission_speckle.
  double stuffSpeckle(std::uint16_t semantic) const;
  /// Throws pcl_smac::Error naming the first knob out of range.
  void validate() const;
  /// Loads a scene file: a YAML mapping of any knob above by its field name (numbers;
  /// `backdrop` and `facade_relief` true or false); knobs it does not name keep their
  /// defaults (an empty file, or one of comments alone, gives SceneParams()). Throws
  /// pcl_smac::Error naming the file and the key for an unknown key, a value of the wrong
  /// type or a knob out of range.
  static SceneParams load(const std::string& path);
};

/// Writes every knob of `params` as a scene file that SceneParams::load reads back to the
/// same values (through a temporary file and a rename); `header` lines become comments first.
void writeSceneFile(const std::string& path, const SceneParams& params, const std::vector<std::string>& header = {});

/// A thing that moves along a road at constant speed; its mesh is in the object frame.
struct MovingThing {
  TriangleMesh mesh;
  int road = 0;
  float s = 0.0f;          ///< Arc length at time 0.
  float lateral = 0.0f;    ///< Offset from the centreline (left positive).
  float speed = 0.0f;      ///< Metres per second along the road (negative: against s).
  /// World pose at time t (seconds).
  Eigen::Affine3f poseAt(const std::vector<Road>& roads, double t) const;
};

struct Scene {
  std::vector<Road> roads;  ///< roads[0] is the ego's street.
  TriangleMesh static_mesh;
  std::vector<MovingThing> moving;
  /// The ego vehicle drives along roads[0] at `ego_lateral`, from s = 0 at time 0.
  float ego_lateral = -1.6f;
  float ego_speed = 0.0f;
  /// Number of thing instances (instance ids run from 1 to thing_count).
  int thing_count = 0;
  /// The slow remission field of stuff surfaces, from SceneParams: its strength, lattice
  /// spacing and seed (one per scene, so the frames of a drive see the same surfaces).
  float stuff_texture = 0.0f;
  float stuff_texture_scale = 2.0f;
  std::uint64_t texture_seed = 0;
  /// Seed of the bump field of bumpy surfaces (SurfaceTag::bump_height).
  std::uint64_t bump_seed = 0;
  /// Ground pose of the ego at time t (on its lane's surface): x forward along the lane.
  Eigen::Affine3f egoPoseAt(double t) const;
};

/// Generates a scene from a seed. `ego_travel` extends the streets ahead of the ego so that
/// a drive of that many metres stays inside the scene; `ego_speed` is stored in the scene.
Scene generateScene(const SceneParams& params, std::uint64_t seed, double ego_speed = 0.0, double ego_travel = 0.0);

}  // namespace pcl_smac::sim
