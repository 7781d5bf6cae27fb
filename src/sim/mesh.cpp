#include "pcl_smac/sim/mesh.h"

#include <cmath>

#include "pcl_smac/sim/random.h"

namespace pcl_smac::sim {

Eigen::Affine3f poseXYZYaw(float x, float y, float z, float yaw) {
  Eigen::Affine3f t = Eigen::Affine3f::Identity();
  t.translate(Eigen::Vector3f(x, y, z));
  t.rotate(Eigen::AngleAxisf(yaw, Eigen::Vector3f::UnitZ()));
  return t;
}

std::uint32_t TriangleMesh::addTag(const SurfaceTag& tag) {
  tags_.push_back(tag);
  return static_cast<std::uint32_t>(tags_.size() - 1);
}

void TriangleMesh::editTags(const std::function<void(SurfaceTag&)>& edit) {
  for (SurfaceTag& t : tags_) edit(t);
}

std::uint32_t TriangleMesh::addVertex(const Eigen::Vector3f& v) {
  vertices_.insert(vertices_.end(), {v.x(), v.y(), v.z()});
  return static_cast<std::uint32_t>(vertices_.size() / 3 - 1);
}

void TriangleMesh::addTriangle(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t tag) {
  indices_.insert(indices_.end(), {a, b, c});
  triangle_tags_.push_back(tag);
}

void TriangleMesh::addQuad(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
                           const Eigen::Vector3f& d, std::uint32_t tag) {
  const auto ia = addVertex(a), ib = addVertex(b), ic = addVertex(c), id = addVertex(d);
  addTriangle(ia, ib, ic, tag);
  addTriangle(ia, ic, id, tag);
}

void TriangleMesh::addBox(const Eigen::Affine3f& pose, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
                          std::uint32_t tag, bool with_bottom) {
  Eigen::Vector3f c[8];
  for (int i = 0; i < 8; ++i)
    c[i] = pose * Eigen::Vector3f((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
  addQuad(c[0], c[1], c[5], c[4], tag);  // -y
  addQuad(c[2], c[6], c[7], c[3], tag);  // +y
  addQuad(c[0], c[4], c[6], c[2], tag);  // -x
  addQuad(c[1], c[3], c[7], c[5], tag);  // +x
  addQuad(c[4], c[5], c[7], c[6], tag);  // top
  if (with_bottom) addQuad(c[0], c[2], c[3], c[1], tag);
}

void TriangleMesh::addBar(const Eigen::Affine3f& pose, const Eigen::Vector3f& p0, const Eigen::Vector3f& p1,
                          float radius, int segments, std::uint32_t tag) {
  const Eigen::Vector3f axis = p1 - p0;
  const float len = axis.norm();
  if (len <= 0.0f || segments < 3) return;
  const Eigen::Vector3f w = axis / len;
  const Eigen::Vector3f helper = std::abs(w.z()) < 0.9f ? Eigen::Vector3f::UnitZ() : Eigen::Vector3f::UnitX();
  const Eigen::Vector3f u = w.cross(helper).normalized();
  const Eigen::Vector3f v = w.cross(u);
  const auto first = static_cast<std::uint32_t>(vertexCount());
  for (int s = 0; s < segments; ++s) {
    const float a = 6.2831853f * s / segments;
    const Eigen::Vector3f off = radius * (std::cos(a) * u + std::sin(a) * v);
    addVertex(pose * (p0 + off));
    addVertex(pose * (p1 + off));
  }
  const auto c0 = addVertex(pose * p0), c1 = addVertex(pose * p1);
  for (int s = 0; s < segments; ++s) {
    const std::uint32_t a0 = first + 2 * s, a1 = a0 + 1;
    const std::uint32_t b0 = first + 2 * ((s + 1) % segments), b1 = b0 + 1;
    addTriangle(a0, b0, b1, tag);
    addTriangle(a0, b1, a1, tag);
    addTriangle(c0, b0, a0, tag);
    addTriangle(c1, a1, b1, tag);
  }
}

void TriangleMesh::addPrism(const Eigen::Affine3f& pose, const std::vector<Eigen::Vector2f>& profile,
                            float y0, float y1, std::uint32_t tag) {
  const int n = static_cast<int>(profile.size());
  if (n < 3) return;
  Eigen::Vector2f centroid = Eigen::Vector2f::Zero();
  for (const auto& p : profile) centroid += p;
  centroid /= static_cast<float>(n);
  const auto first = static_cast<std::uint32_t>(vertexCount());
  for (const auto& p : profile) {
    addVertex(pose * Eigen::Vector3f(p.x(), y0, p.y()));
    addVertex(pose * Eigen::Vector3f(p.x(), y1, p.y()));
  }
  const auto c0 = addVertex(pose * Eigen::Vector3f(centroid.x(), y0, centroid.y()));
  const auto c1 = addVertex(pose * Eigen::Vector3f(centroid.x(), y1, centroid.y()));
  for (int i = 0; i < n; ++i) {
    const std::uint32_t a0 = first + 2 * i, a1 = a0 + 1;
    const std::uint32_t b0 = first + 2 * ((i + 1) % n), b1 = b0 + 1;
    addTriangle(a0, b0, b1, tag);
    addTriangle(a0, b1, a1, tag);
    addTriangle(c0, b0, a0, tag);
    addTriangle(c1, a1, b1, tag);
  }
}

void TriangleMesh::addBlob(const Eigen::Affine3f& pose, const Eigen::Vector3f& centre, const Eigen::Vector3f& radii,
                           int rings, int segments, float roughness, Rng& rng, std::uint32_t tag) {
  // A few random low-frequency lobes make crowns and bushes irregular but closed.
  float amp[4], fu[4], fv[4], ph[4];
  for (int k = 0; k < 4; ++k) {
    amp[k] = static_cast<float>(rng.uniform(0.3, 1.0)) * roughness / 2.0f;
    fu[k] = static_cast<float>(rng.uniformInt(1, 4));
    fv[k] = static_cast<float>(rng.uniformInt(1, 3));
    ph[k] = static_cast<float>(rng.uniform(0.0, 6.2831853));
  }
  const auto first = static_cast<std::uint32_t>(vertexCount());
  for (int r = 0; r <= rings; ++r) {
    const float theta = 3.14159265f * r / rings;
    for (int s = 0; s < segments; ++s) {
      const float phi = 6.2831853f * s / segments;
      float scale = 1.0f;
      for (int k = 0; k < 4; ++k) scale += amp[k] * std::sin(fu[k] * phi + ph[k]) * std::sin(fv[k] * theta + ph[k]);
      const Eigen::Vector3f d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
      addVertex(pose * (centre + scale * d.cwiseProduct(radii)));
    }
  }
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const std::uint32_t a = first + r * segments + s, b = first + r * segments + (s + 1) % segments;
      const std::uint32_t c = a + segments, d = b + segments;
      if (r > 0) addTriangle(a, c, b, tag);
      if (r < rings - 1) addTriangle(b, c, d, tag);
    }
}

void TriangleMesh::addGroundRect(const Eigen::Affine3f& pose, float x0, float y0, float x1, float y1, float z,
                                 std::uint32_t tag) {
  addQuad(pose * Eigen::Vector3f(x0, y0, z), pose * Eigen::Vector3f(x1, y0, z), pose * Eigen::Vector3f(x1, y1, z),
          pose * Eigen::Vector3f(x0, y1, z), tag);
}

void TriangleMesh::addHeightField(float x0, float y0, float x1, float y1, int nx, int ny,
                                  const std::function<float(float, float)>& height, std::uint32_t tag) {
  const auto first = static_cast<std::uint32_t>(vertexCount());
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const float x = x0 + (x1 - x0) * i / nx, y = y0 + (y1 - y0) * j / ny;
      addVertex(Eigen::Vector3f(x, y, height(x, y)));
    }
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::uint32_t a = first + j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
      addTriangle(a, b, d, tag);
      addTriangle(a, d, c, tag);
    }
}

void TriangleMesh::append(const TriangleMesh& other, const Eigen::Affine3f& pose) {
  const auto vbase = static_cast<std::uint32_t>(vertexCount());
  const auto tbase = static_cast<std::uint32_t>(tags_.size());
  vertices_.reserve(vertices_.size() + other.vertices_.size());
  for (std::size_t i = 0; i < other.vertices_.size(); i += 3)
    addVertex(pose * Eigen::Vector3f(other.vertices_[i], other.vertices_[i + 1], other.vertices_[i + 2]));
  for (auto i : other.indices_) indices_.push_back(i + vbase);
  for (auto t : other.triangle_tags_) triangle_tags_.push_back(t + tbase);
  tags_.insert(tags_.end(), other.tags_.begin(), other.tags_.end());
}

void TriangleMesh::reserve(std::size_t vertices, std::size_t triangles) {
  vertices_.reserve(3 * vertices);
  indices_.reserve(3 * triangles);
  triangle_tags_.reserve(triangles);
}

void TriangleMesh::clear() {
  vertices_.clear();
  indices_.clear();
  triangle_tags_.clear();
  tags_.clear();
}

}  // namespace pcl_smac::sim
