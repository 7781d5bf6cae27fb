#pragma once
/// \file mesh.h
/// Triangle meshes of the simulated world: every triangle carries a surface tag (the
/// SemanticKITTI raw class, the thing instance and the material), and a few builders add
/// the primitives the scene model is made of (boxes, bars, prisms, ellipsoids, ground
/// patches, height fields).

#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Geometry>

namespace pcl_smac::sim {

class Rng;

/// What a ray that hits a triangle reports.
struct SurfaceTag {
  std::uint16_t semantic = 0;  ///< Raw SemanticKITTI id (10 car, 40 road, 252 moving-car, ...).
  std::uint16_t instance = 0;  ///< Thing instance id, 0 for stuff.
  float albedo = 0.3f;         ///< Diffuse reflectivity at 905 nm, in [0, 1].
  float no_return = 0.0f;      ///< Probability that a hit gives no return (glass, black paint).
  /// Probability that the ray goes on through the surface (glass, foliage, mesh fences) and
  /// returns from what is behind it.
  float transmission = 0.0f;
  /// Mean depth (metres, exponentially distributed) behind the surface at which a return comes
  /// back: the beam's footprint meets leaves at many depths inside a crown or hedge.
  float depth_scatter = 0.0f;
  /// Mean depth (metres, exponentially distributed) below the surface, along its normal, at
  /// which a return comes back: grass blades stand above the soil, so a ray meets them at some
  /// height and its range grows by that depth over the incidence cosine (at most 20 times it).
  float height_scatter = 0.0f;
  /// Standard deviation (metres) of a smooth field of bumps over the surface, with lattice
  /// spacing `bump_scale` (seed Scene::bump_seed): a return comes back from the surface moved
  /// along its normal by the field where the ray met it (over the ground plane where the
  /// surface faces up, over space elsewhere), its range changed by that offset over the
  /// incidence cosine (at most 20 times it). Neighbouring returns see the same bumps, as on
  /// real grass, soil and facades.
  float bump_height = 0.0f;
  float bump_scale = 1.0f;
  /// Relative standard deviation of the remission noise of each return from the surface.
  float speckle = 0.15f;
};

/// Vertices, triangles and per-triangle tags. Builders take a transform from the
/// primitive's local frame to the mesh frame.
class TriangleMesh {
 public:
  /// Registers a tag and returns its index.
  std::uint32_t addTag(const SurfaceTag& tag);
  std::uint32_t addVertex(const Eigen::Vector3f& v);
  void addTriangle(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t tag);
  /// A planar quad a-b-c-d (in order around its edge).
  void addQuad(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
               const Eigen::Vector3f& d, std::uint32_t tag);
  /// An axis-aligned box [lo, hi] in the local frame of `pose`.
  void addBox(const Eigen::Affine3f& pose, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
              std::uint32_t tag, bool with_bottom = false);
  /// A closed cylinder of `radius` from p0 to p1 (local frame) with `segments` sides.
  void addBar(const Eigen::Affine3f& pose, const Eigen::Vector3f& p0, const Eigen::Vector3f& p1,
              float radius, int segments, std::uint32_t tag);
  /// A side profile (x, z polygon, star-shaped around its centroid) extruded along local y
  /// from y0 to y1: car and truck bodies.
  void addPrism(const Eigen::Affine3f& pose, const std::vector<Eigen::Vector2f>& profile_xz,
                float y0, float y1, std::uint32_t tag);
  /// An ellipsoid with radii `radii`, its radius perturbed by up to `roughness` (a fraction)
  /// with a smooth random lobe pattern drawn from `rng`: tree crowns, bushes, heads.
  void addBlob(const Eigen::Affine3f& pose, const Eigen::Vector3f& centre, const Eigen::Vector3f& radii,
               int rings, int segments, float roughness, Rng& rng, std::uint32_t tag);
  /// A horizontal rectangle [x0,x1] x [y0,y1] at height z (local frame), facing up.
  void addGroundRect(const Eigen::Affine3f& pose, float x0, float y0, float x1, float y1, float z,
                     std::uint32_t tag);
  /// A height field z = height(x, y) over a world-aligned rectangle with nx x ny cells.
  void addHeightField(float x0, float y0, float x1, float y1, int nx, int ny,
                      const std::function<float(float, float)>& height, std::uint32_t tag);
  /// Appends another mesh transformed by `pose` (its tags are copied).
  void append(const TriangleMesh& other, const Eigen::Affine3f& pose = Eigen::Affine3f::Identity());

  std::size_t vertexCount() const { return vertices_.size() / 3; }
  std::size_t triangleCount() const { return triangle_tags_.size(); }
  /// x, y, z per vertex.
  const std::vector<float>& vertices() const { return vertices_; }
  /// Three vertex indices per triangle.
  const std::vector<std::uint32_t>& indices() const { return indices_; }
  /// Tag index of each triangle.
  const std::vector<std::uint32_t>& triangleTags() const { return triangle_tags_; }
  const std::vector<SurfaceTag>& tags() const { return tags_; }
  /// Applies `edit` to every registered tag (the triangles keep their tag indices).
  void editTags(const std::function<void(SurfaceTag&)>& edit);
  const SurfaceTag& tagOfTriangle(std::uint32_t triangle) const { return tags_[triangle_tags_[triangle]]; }
  void clear();
  /// Reserves room for this many vertices and triangles (avoids regrowth).
  void reserve(std::size_t vertices, std::size_t triangles);

 private:
  std::vector<float> vertices_;
  std::vector<std::uint32_t> indices_;
  std::vector<std::uint32_t> triangle_tags_;
  std::vector<SurfaceTag> tags_;
};

/// A rigid transform: rotation by `yaw` about z, then translation to (x, y, z).
Eigen::Affine3f poseXYZYaw(float x, float y, float z, float yaw);

}  // namespace pcl_smac::sim
