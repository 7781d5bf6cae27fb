#include "pcl_smac/sim/ray_caster.h"

#include <algorithm>
#include <cstring>
#include <mutex>
#include <string>

#include <embree3/rtcore.h>

#include "pcl_smac/core/error.h"
#include "pcl_smac/sim/mesh.h"

namespace pcl_smac::sim {
namespace {

// One Embree device for the process: it is thread-safe and costly to create.
RTCDevice sharedDevice() {
  static RTCDevice device = [] {
    RTCDevice d = rtcNewDevice(nullptr);
    if (!d) throw Error("cannot create the Embree device (error " + std::to_string(rtcGetDeviceError(nullptr)) + ")");
    return d;
  }();
  return device;
}

void fillBuffers(RTCGeometry geometry, const TriangleMesh& mesh, unsigned slot, bool indices) {
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, slot, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), mesh.vertexCount()));
  if (!mesh.vertices().empty()) std::memcpy(v, mesh.vertices().data(), mesh.vertices().size() * sizeof(float));
  if (indices) {
    auto* i = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(unsigned), mesh.triangleCount()));
    if (!mesh.indices().empty()) std::memcpy(i, mesh.indices().data(), mesh.indices().size() * sizeof(unsigned));
  }
}

}  // namespace

struct StaticGeometry::Impl {
  RTCScene scene = nullptr;
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
  }
};

namespace {

void attachTriangles(RTCDevice device, RTCScene scene, const TriangleMesh& mesh, unsigned id) {
  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  // A scene with geometries is built in two levels, and each geometry's own BVH takes the
  // geometry's quality, not the scene's: without this, the SAH builder (4x the build time of
  // the Morton one here, for ~10 % faster rays on the one scan each scene serves).
  rtcSetGeometryBuildQuality(g, RTC_BUILD_QUALITY_LOW);
  fillBuffers(g, mesh, 0, true);
  rtcCommitGeometry(g);
  rtcAttachGeometryByID(scene, g, id);
  rtcReleaseGeometry(g);
}

void checkDevice(RTCDevice device) {
  const RTCError err = rtcGetDeviceError(device);
  if (err != RTC_ERROR_NONE) throw Error("Embree failed to build the scene (error " + std::to_string(err) + ")");
}

}  // namespace

StaticGeometry::StaticGeometry(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>()) {
  RTCDevice device = sharedDevice();
  impl_->scene = rtcNewScene(device);
  if (!impl_->scene) throw Error("cannot create an Embree scene");
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_LOW);
  if (mesh.triangleCount() > 0) attachTriangles(device, impl_->scene, mesh, 0);
  rtcCommitScene(impl_->scene);
  checkDevice(device);
}

StaticGeometry::~StaticGeometry() = default;

struct RayCaster::Impl {
  RTCScene scene = nullptr;
  unsigned moving_id = RTC_INVALID_GEOMETRY_ID;
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
  }
};

namespace {

void attachMoving(RTCDevice device, RTCScene scene, const TriangleMesh* begin, const TriangleMesh* end, unsigned id) {
  if (end && (end->vertexCount() != begin->vertexCount() || end->triangleCount() != begin->triangleCount()))
    throw Error("moving mesh: begin and end poses have different topology");
  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetGeometryBuildQuality(g, RTC_BUILD_QUALITY_LOW);
  if (end) {
    rtcSetGeometryTimeStepCount(g, 2);
    fillBuffers(g, *begin, 0, true);
    fillBuffers(g, *end, 1, false);
  } else {
    fillBuffers(g, *begin, 0, true);
  }
  rtcCommitGeometry(g);
  rtcAttachGeometryByID(scene, g, id);
  rtcReleaseGeometry(g);
}

}  // namespace

RayCaster::RayCaster(const TriangleMesh& static_mesh, const TriangleMesh* moving_begin, const TriangleMesh* moving_end)
    : impl_(std::make_unique<Impl>()) {
  RTCDevice device = sharedDevice();
  impl_->scene = rtcNewScene(device);
  if (!impl_->scene) throw Error("cannot create an Embree scene");
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_LOW);
  if (static_mesh.triangleCount() > 0) attachTriangles(device, impl_->scene, static_mesh, 0);
  if (moving_begin && moving_begin->triangleCount() > 0) {
    impl_->moving_id = 1;
    attachMoving(device, impl_->scene, moving_begin, moving_end, impl_->moving_id);
  }
  rtcCommitScene(impl_->scene);
  checkDevice(device);
}

RayCaster::RayCaster(const StaticGeometry& static_geometry, const TriangleMesh* moving_begin,
                     const TriangleMesh* moving_end)
    : impl_(std::make_unique<Impl>()) {
  RTCDevice device = sharedDevice();
  impl_->scene = rtcNewScene(device);
  if (!impl_->scene) throw Error("cannot create an Embree scene");
  // Two levels: an instance of the prebuilt static scene (identity transform) and the
  // moving triangles; hits in the instance report geometry 0 like the one-level build.
  RTCGeometry inst = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_INSTANCE);
  rtcSetGeometryInstancedScene(inst, static_geometry.impl_->scene);
  const float identity[12] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
  rtcSetGeometryTransform(inst, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, identity);
  rtcCommitGeometry(inst);
  rtcAttachGeometryByID(impl_->scene, inst, 0);
  rtcReleaseGeometry(inst);
  if (moving_begin && moving_begin->triangleCount() > 0) {
    impl_->moving_id = 1;
    attachMoving(device, impl_->scene, moving_begin, moving_end, impl_->moving_id);
  }
  rtcCommitScene(impl_->scene);
  checkDevice(device);
}

RayCaster::~RayCaster() = default;

void RayCaster::castPacket(const Ray* rays, int count, RayHit* hits) const {
  if (count < 1 || count > 16) throw Error("RayCaster::castPacket takes 1 to 16 rays");
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  // Two packets of 8: AVX2's width, which Embree traverses natively.
  for (int base = 0; base < count; base += 8) {
    const int n = std::min(8, count - base);
    alignas(32) RTCRayHit8 packet;
    alignas(32) int valid[8];
    for (int k = 0; k < 8; ++k) {
      valid[k] = k < n ? -1 : 0;
      const Ray& r = rays[base + (k < n ? k : 0)];
      packet.ray.org_x[k] = r.origin.x();
      packet.ray.org_y[k] = r.origin.y();
      packet.ray.org_z[k] = r.origin.z();
      packet.ray.dir_x[k] = r.direction.x();
      packet.ray.dir_y[k] = r.direction.y();
      packet.ray.dir_z[k] = r.direction.z();
      packet.ray.tnear[k] = r.t_near;
      packet.ray.tfar[k] = r.t_far;
      packet.ray.time[k] = r.time;
      packet.ray.mask[k] = 0xFFFFFFFFu;
      packet.ray.id[k] = static_cast<unsigned>(k);
      packet.ray.flags[k] = 0;
      packet.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      packet.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect8(valid, impl_->scene, &context, &packet);
    for (int k = 0; k < n; ++k) {
      RayHit& h = hits[base + k];
      h.hit = packet.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
      if (!h.hit) continue;
      h.distance = packet.ray.tfar[k];
      h.normal = Eigen::Vector3f(packet.hit.Ng_x[k], packet.hit.Ng_y[k], packet.hit.Ng_z[k]).normalized();
      h.moving = packet.hit.instID[0][k] == RTC_INVALID_GEOMETRY_ID && packet.hit.geomID[k] == impl_->moving_id;
      h.triangle = packet.hit.primID[k];
    }
  }
}

void RayCaster::cast(const std::vector<Ray>& rays, std::vector<RayHit>& hits) const {
  hits.resize(rays.size());
  for (std::size_t base = 0; base < rays.size(); base += 16)
    castPacket(rays.data() + base, static_cast<int>(std::min<std::size_t>(16, rays.size() - base)), hits.data() + base);
}

RayHit RayCaster::cast(const Ray& ray) const {
  std::vector<RayHit> hits;
  cast(std::vector<Ray>{ray}, hits);
  return hits[0];
}

}  // namespace pcl_smac::sim
