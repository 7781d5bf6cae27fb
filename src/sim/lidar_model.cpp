#include "pcl_smac/sim/lidar_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "pcl_smac/core/class_config.h"
#include "pcl_smac/sim/random.h"
#include "pcl_smac/sim/ray_caster.h"
#include "pcl_smac/sim/scene.h"
#include "remission_texture.h"

namespace pcl_smac::sim {
namespace {

// The random draws of one ray come from three hashes of (seed, ray index): each 64-bit
// hash is split into four 16-bit uniforms; a Gaussian is the Irwin-Hall sum of four of
// them (mean 0, variance 1 after scaling, tails cut at +-3.46), which is cheap and close
// enough for sensor noise.
struct RayRandom {
  std::uint64_t h[3];
  RayRandom(std::uint64_t key, std::uint64_t index) {
    h[0] = mix64(key ^ (index * 0x9E3779B97F4A7C15ull));
    h[1] = mix64(h[0] ^ 0xA5A5A5A5A5A5A5A5ull);
    h[2] = mix64(h[1] ^ 0x5A5A5A5A5A5A5A5Aull);
  }
  /// Uniform in [0, 1) from 16-bit slot k (0..3) of hash j.
  float uniform(int j, int k) const { return static_cast<float>((h[j] >> (16 * k)) & 0xFFFFu) * (1.0f / 65536.0f); }
  /// Approximately standard normal from the four slots of hash j.
  float normal(int j) const {
    return (uniform(j, 0) + uniform(j, 1) + uniform(j, 2) + uniform(j, 3) - 2.0f) * 1.7320508f;
  }
};

// Reflectivity seen by the sensor: the material albedo, mildly dependent on the incidence
// angle (KITTI remission is calibrated and nearly flat in angle; grazing hits are darker).
float apparentReflectivity(float albedo, float cos_incidence) { return albedo * (0.55f + 0.45f * cos_incidence); }


// The remission transfer of a raw class. A moving road user is made of the same materials
// as a parked one (SemanticKITTI only splits them by motion), so a moving class without a
// table of its own takes its static counterpart's.
const RemissionTransfer* remissionTransferOf(const SensorParams& sensor, std::uint16_t semantic) {
  static constexpr std::pair<std::uint16_t, std::uint16_t> kStaticOf[] = {
      {252, 10}, {253, 31}, {254, 30}, {255, 32}, {256, 16}, {257, 13}, {258, 18}, {259, 20}};
  auto it = sensor.remission_transfer.find(semantic);
  for (const auto& [moving, parked] : kStaticOf)
    if (it == sensor.remission_transfer.end() && semantic == moving) it = sensor.remission_transfer.find(parked);
  return it == sensor.remission_transfer.end() ? nullptr : &it->second;
}

// The remission transfers of one scan, indexed, by raw class id: the per-point lookup is an
// array read and a few steps through the quantiles.
class RemissionTransfers {
 public:
  explicit RemissionTransfers(const SensorParams& sensor) : sensor_(&sensor), by_id_(kIds, nullptr) {
    for (const auto& entry : sensor.remission_transfer) tables_.emplace(&entry.second, RemissionTransferTable(entry.second));
    for (std::size_t id = 0; id < kIds; ++id)
      if (const RemissionTransfer* t = remissionTransferOf(sensor, static_cast<std::uint16_t>(id))) by_id_[id] = &tables_.at(t);
  }
  /// `remission` transferred for raw class `semantic` (unchanged for a class without a transfer).
  float apply(std::uint16_t semantic, float remission) const {
    if (semantic < kIds) return by_id_[semantic] ? static_cast<float>(by_id_[semantic]->apply(remission)) : remission;
    const RemissionTransfer* t = remissionTransferOf(*sensor_, semantic);
    return t ? static_cast<float>(t->apply(remission)) : remission;
  }

 private:
  static constexpr std::size_t kIds = 260;  // SemanticKITTI's raw ids are below 260
  const SensorParams* sensor_;
  std::map<const RemissionTransfer*, RemissionTransferTable> tables_;  // by the transfer it indexes
  std::vector<const RemissionTransferTable*> by_id_;
};

// Pose steps over a sweep with fitted lasers (their firing times do not fall on image columns).
constexpr int kPoseSteps = 4096;

// One ray of the sweep in the sensor frame at its firing time.
struct Firing {
  Eigen::Vector3f origin;     // the laser's origin
  Eigen::Vector3f direction;  // unit
  float time;                 // fraction of the sweep period at which it fires
  float drop_rate;            // the laser's own share of lost returns
  std::uint64_t index;        // key of its random draws
  std::uint32_t laser;        // the beam or laser that fires it
  float remission_gain;       // the laser's sensitivity
  float parity;               // the firing's alternation factor (SensorParams::remission_parity)
};

Eigen::Matrix3f mountRotation(const SensorParams& sensor) {
  return (Eigen::AngleAxisf(static_cast<float>(sensor.mount_pitch_deg * M_PI / 180.0), Eigen::Vector3f::UnitY()) *
          Eigen::AngleAxisf(static_cast<float>(sensor.mount_roll_deg * M_PI / 180.0), Eigen::Vector3f::UnitX()))
      .toRotationMatrix();
}

std::vector<Firing> sweepFirings(const SensorParams& sensor, std::uint64_t key) {
  const int width = sensor.width;
  // Consecutive firings of a laser alternate in remission (SensorParams::remission_parity).
  const float parity[2] = {static_cast<float>(std::exp(-sensor.remission_parity)),
                           static_cast<float>(std::exp(sensor.remission_parity))};
  std::vector<Firing> out;
  if (sensor.lasers.empty()) {
    const std::vector<double> elevations = sensor.beamElevationsDeg();
    const float yaw_step = static_cast<float>(2.0 * M_PI / width);
    out.reserve(elevations.size() * static_cast<std::size_t>(width));
    for (std::size_t b = 0; b < elevations.size(); ++b) {
      const float el = static_cast<float>(elevations[b] * M_PI / 180.0);
      const float ce = std::cos(el), se = std::sin(el);
      for (int c = 0; c < width; ++c) {
        const std::uint64_t i = b * static_cast<std::uint64_t>(width) + static_cast<std::uint64_t>(c);
        const double yaw = M_PI * (1.0 - 2.0 * (c + 0.5) / width);
        const float cyaw = static_cast<float>(std::cos(yaw)), syaw = static_cast<float>(std::sin(yaw));
        const float d = -0.8f * yaw_step * (static_cast<float>((mix64(key + i) & 0xFFFFu) * (1.0 / 65536.0)) - 0.5f);
        const float cy = cyaw - d * syaw, sy = syaw + d * cyaw;
        out.push_back({Eigen::Vector3f::Zero(), Eigen::Vector3f(ce * cy, ce * sy, se),
                       static_cast<float>((c + 0.5) / width), 0.0f, i, static_cast<std::uint32_t>(b), 1.0f, parity[c % 2]});
      }
    }
    return out;
  }
  std::uint64_t stride = static_cast<std::uint64_t>(width);
  std::size_t total = 0;
  for (const LaserGeometry& l : sensor.lasers) {
    stride = std::max<std::uint64_t>(stride, static_cast<std::uint64_t>(l.firings));
    total += static_cast<std::size_t>(l.firings > 0 ? l.firings : width);
  }
  out.reserve(total);
  for (std::size_t b = 0; b < sensor.lasers.size(); ++b) {
    const LaserGeometry& l = sensor.lasers[b];
    const int n = l.firings > 0 ? l.firings : width;
    const double step = 2.0 * M_PI / n;
    // A real laser fires at a steady rate (its azimuth steps vary by a few percent), at its
    // own phase relative to the other lasers.
    const double phase = step * static_cast<double>(mix64(0x1A5E4ull + b) & 0xFFFFu) / 65536.0;
    for (int c = 0; c < n; ++c) {
      const std::uint64_t i = b * stride + static_cast<std::uint64_t>(c);
      const double jitter = 0.1 * step * ((mix64(key + i) & 0xFFFFu) * (1.0 / 65536.0) - 0.5);
      // std::remainder(a, 2 pi) for a in (-step, 2 pi + 2 step): a - 2 pi above pi, exact there
      // (Sterbenz), a itself below; the same value without the library call.
      const double a = c * step + phase + jitter;
      const double yaw = a > M_PI ? a - 2.0 * M_PI : a;
      const double el = (l.elevation_deg + l.sin_deg * std::sin(yaw) + l.cos_deg * std::cos(yaw)) * M_PI / 180.0;
      // The sensor spins clockwise (azimuth falling with time) and the sweep starts facing
      // backwards, as the spec-sheet sweep and KITTI's scans do (their seam lies behind).
      const double fired_at = c * step + phase;
      const double turned = std::clamp((M_PI - (fired_at > M_PI ? fired_at - 2.0 * M_PI : fired_at)) / (2.0 * M_PI), 0.0, 1.0);
      double drop = l.drop_rate;
      if (!l.sector_drop.empty()) {
        const double sector = (yaw + M_PI) / (2.0 * M_PI) * static_cast<double>(l.sector_drop.size());
        drop = l.sector_drop[std::min(l.sector_drop.size() - 1, static_cast<std::size_t>(std::max(0.0, sector)))];
      }
      out.push_back({Eigen::Vector3f(0.0f, 0.0f, static_cast<float>(l.origin_z)),
                     Eigen::Vector3f(static_cast<float>(std::cos(el) * std::cos(yaw)),
                                     static_cast<float>(std::cos(el) * std::sin(yaw)), static_cast<float>(std::sin(el))),
                     static_cast<float>(turned), static_cast<float>(drop), i, static_cast<std::uint32_t>(b),
                     static_cast<float>(l.remission_gain), parity[c % 2]});
    }
  }
  return out;
}

}  // namespace

SimulatedScan scanScene(const Scene& scene, const SensorParams& sensor, const SweepTiming& timing,
                        std::uint64_t noise_seed, const StaticGeometry* prebuilt) {
  sensor.validate();
  const float h = static_cast<float>(sensor.mount_height);
  const std::uint64_t key = mix64(noise_seed ^ 0xC0FFEEull);

  // Moving things at the start (and, with a rolling shutter, the end) of the sweep.
  TriangleMesh moving_begin, moving_end;
  for (const MovingThing& m : scene.moving) {
    moving_begin.append(m.mesh, m.poseAt(scene.roads, timing.start));
    if (timing.rolling_shutter) moving_end.append(m.mesh, m.poseAt(scene.roads, timing.start + timing.period));
  }
  const TriangleMesh* end = timing.rolling_shutter ? &moving_end : nullptr;
  const RayCaster caster = prebuilt ? RayCaster(*prebuilt, &moving_begin, end) : RayCaster(scene.static_mesh, &moving_begin, end);

  // The firings of the sweep, beam by beam from the top beam. Without fitted lasers: the
  // KITTI column order (column 0 looks backwards, yaw = +pi, and yaw decreases with the
  // column), one firing per image column, each ray's azimuth jittered by up to 0.4 of a
  // step (the real sensor's firing does not fall on the image grid). With fitted lasers:
  // each laser's own firings per revolution, written as KITTI stores them (from facing
  // forward, azimuth rising), elevation tilted with the azimuth, fired from the laser's
  // own origin.
  const std::vector<Firing> firings = sweepFirings(sensor, key);
  // Sensor pose per firing time step (one pose for all firings without a rolling shutter).
  const int steps = sensor.lasers.empty() ? sensor.width : kPoseSteps;
  std::vector<Eigen::Affine3f> poses(timing.rolling_shutter ? static_cast<std::size_t>(steps) : 1);
  const Eigen::Affine3f mount = Eigen::Translation3f(0, 0, h) * mountRotation(sensor);
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const double t = timing.rolling_shutter ? timing.start + timing.period * (k + 0.5) / steps : timing.start;
    poses[k] = scene.egoPoseAt(t) * mount;
  }
  const auto poseAt = [&](const Firing& fire) -> const Eigen::Affine3f& {
    if (poses.size() == 1) return poses[0];
    return poses[std::min<std::size_t>(poses.size() - 1, static_cast<std::size_t>(fire.time * steps))];
  };
  // Deskewing (as SemanticKITTI's scans are): every point in the sensor frame at mid-sweep
  // instead of the frame at its firing time.
  const Eigen::Affine3f reference_inverse = (scene.egoPoseAt(timing.deskewTime()) * mount).inverse();
  const bool deskew = timing.rolling_shutter && timing.deskew;

  const RemissionTransfers transfers(sensor);
  SimulatedScan scan;
  scan.cloud.reserve(firings.size());
  scan.labels.reserve(firings.size());
  const float max_range = static_cast<float>(sensor.max_range), min_range = static_cast<float>(sensor.min_range);
  const float t_far = static_cast<float>(sensor.max_range + 3.0 * sensor.range_noise_std);
  // A ray's random draws are hashes of its index, so whether its return is dropped (the
  // sensor's dropout and the laser's own rate) is known before it is cast: such rays are not
  // cast at all, which gives the same scan as casting them and dropping the return.
  const auto dropDraw = [](const RayRandom& rnd) {
    return static_cast<float>(mix64(rnd.h[2] ^ 0x3C3C3C3C3C3C3C3Cull) & 0xFFFFu) * (1.0f / 65536.0f);
  };
  const auto dropped = [&](const Firing& fire) {
    const RayRandom rnd(key, fire.index);
    if (rnd.uniform(0, 0) < sensor.dropout_rate) return true;
    return fire.drop_rate > 0.0f && dropDraw(rnd) < fire.drop_rate;
  };
  std::vector<std::uint32_t> cast_order;
  cast_order.reserve(firings.size());
  if (sensor.drop_run_length <= 1.0) {
    for (std::size_t f = 0; f < firings.size(); ++f)
      if (!dropped(firings[f])) cast_order.push_back(static_cast<std::uint32_t>(f));
  } else {
    // Lost returns in runs along each laser (a two-state chain over its firings in order):
    // a run ends after each firing with probability 1 / drop_run_length and starts with the
    // probability that keeps the share of lost firings at the local rate p (from keeping:
    // p / ((1 - p) L); when that exceeds 1, runs start at once and end with (1 - p) / p).
    const double exit_rate = 1.0 / sensor.drop_run_length;
    std::uint32_t laser = std::numeric_limits<std::uint32_t>::max();
    bool in_run = false;
    for (std::size_t f = 0; f < firings.size(); ++f) {
      const Firing& fire = firings[f];
      const double p = 1.0 - (1.0 - sensor.dropout_rate) * (1.0 - static_cast<double>(fire.drop_rate));
      const double u = dropDraw(RayRandom(key, fire.index));
      if (fire.laser != laser) {  // each laser starts in its stationary state
        laser = fire.laser;
        in_run = u < p;
      } else if (in_run) {
        in_run = p > 0.0 && u >= std::min(exit_rate, (1.0 - p) / p);
      } else {
        in_run = p > 0.0 && u < std::min(1.0, p / ((1.0 - p) * sensor.drop_run_length));
      }
      if (!in_run) cast_order.push_back(static_cast<std::uint32_t>(f));
    }
  }
  Ray rays[16];
  RayHit hits[16];
  for (std::size_t f0 = 0; f0 < cast_order.size(); f0 += 16) {
    const int n = static_cast<int>(std::min<std::size_t>(16, cast_order.size() - f0));
    for (int k = 0; k < n; ++k) {
      const Firing& fire = firings[cast_order[f0 + k]];
      const Eigen::Affine3f& pose = poseAt(fire);
      Ray& r = rays[k];
      r.origin = pose * fire.origin;
      r.direction = pose.linear() * fire.direction;
      r.t_near = min_range;
      r.t_far = t_far;
      r.time = timing.rolling_shutter ? fire.time : 0.0f;
    }
    caster.castPacket(rays, n, hits);
    for (int k = 0; k < n; ++k) {
      RayHit hit = hits[k];
      if (!hit.hit) continue;  // sky or beyond range
      const Firing& fire = firings[cast_order[f0 + k]];
      const RayRandom rnd(key, fire.index);
      const SurfaceTag* tag_ptr =
          hit.moving ? &moving_begin.tagOfTriangle(hit.triangle) : &scene.static_mesh.tagOfTriangle(hit.triangle);
      // Through glass, foliage and mesh fences: the ray may go on and return from behind.
      for (std::uint64_t pass = 0; pass < 3 && tag_ptr->transmission > 0.0f; ++pass) {
        const float u_pass = static_cast<float>(mix64(rnd.h[2] + pass) & 0xFFFFu) * (1.0f / 65536.0f);
        if (u_pass >= tag_ptr->transmission) break;
        Ray through = rays[k];
        through.t_near = hit.distance + 0.05f;
        hit = caster.cast(through);
        if (!hit.hit) break;
        tag_ptr = hit.moving ? &moving_begin.tagOfTriangle(hit.triangle) : &scene.static_mesh.tagOfTriangle(hit.triangle);
      }
      if (!hit.hit) continue;
      const SurfaceTag& tag = *tag_ptr;
      if (tag.no_return > 0.0f && rnd.uniform(0, 1) < tag.no_return) continue;
      const float cos_inc = std::abs(hit.normal.dot(rays[k].direction));
      const float reflectivity = apparentReflectivity(tag.albedo, cos_inc);
      // Weak returns fade out with range: the HDL-64E reaches ~120 m at 80 % reflectivity
      // and ~50 m at 10 %; the received power falls with the square of the range. The
      // detection threshold is sharp (a few percent of the reach): a surface far out returns
      // or not as a whole, it is not speckled with lost rays.
      const float reach = max_range * std::sqrt(std::max(reflectivity, 1e-3f) / 0.8f);
      if (hit.distance > 0.75f * reach) {
        const float p_detect = 1.0f / (1.0f + std::exp((hit.distance - reach) / (0.05f * reach)));
        if (rnd.uniform(0, 2) > p_detect) continue;
      }
      float range = hit.distance + static_cast<float>(sensor.range_noise_std) * rnd.normal(1);
      if (tag.depth_scatter > 0.0f) {
        const float u_depth = static_cast<float>(mix64(rnd.h[2] ^ 0xDE9711ull) & 0xFFFFu) * (1.0f / 65536.0f);
        range -= tag.depth_scatter * std::log(1.0f - u_depth);
      }
      if (tag.height_scatter > 0.0f) {
        const float u_height = static_cast<float>(mix64(rnd.h[2] ^ 0x6A55E3ull) & 0xFFFFu) * (1.0f / 65536.0f);
        range -= tag.height_scatter * std::log(1.0f - u_height) / std::max(cos_inc, 0.05f);
      }
      if (tag.bump_height > 0.0f) {  // a smooth field along the normal: neighbours share it
        Eigen::Vector3f at = rays[k].origin + rays[k].direction * hit.distance;
        if (std::abs(hit.normal.z()) > 0.7f) at.z() = 0.0f;  // ground: a height field over the plane
        range -= tag.bump_height * detail::remissionTexture(at, tag.bump_scale, scene.bump_seed) /
                 std::max(cos_inc, 0.05f);
      }
      if (range < min_range || range > max_range) continue;
      // The surface's per-return noise; on stuff also the scene's slow field over the
      // surface, evaluated where the ray hit it.
      float relative = tag.speckle * rnd.normal(2);
      if (tag.instance == 0 && scene.stuff_texture > 0.0f) {
        const Eigen::Vector3f at = rays[k].origin + rays[k].direction * hit.distance;
        relative += scene.stuff_texture * detail::remissionTexture(at, scene.stuff_texture_scale, scene.texture_seed);
      }
      float remission = reflectivity * (1.0f + relative) + 0.01f * (2.0f * rnd.uniform(0, 3) - 1.0f);
      remission *= fire.remission_gain;  // the laser's sensitivity, before the transfer (fitted with it)
      remission = transfers.apply(tag.semantic, remission);
      // The firing's parity where it was measured, on the real remission: after the transfer
      // (one that stretches a class would amplify it).
      remission *= fire.parity;
      if (!sensor.remission_by_range.empty()) {  // far returns darken and are stored as 0 (fitted)
        const RemissionRangeRow at = sensor.remissionAtRange(range);
        const float u_zero = static_cast<float>(mix64(rnd.h[0] ^ 0x2E40ull) & 0xFFFFu) * (1.0f / 65536.0f);
        remission = u_zero < at.zero ? 0.0f : remission * static_cast<float>(at.gain);
      }
      remission = std::round(std::clamp(remission, 0.0f, 1.0f) * 100.0f) / 100.0f;  // KITTI stores 0.01 steps
      Eigen::Vector3f q = fire.origin + fire.direction * range;
      if (deskew) q = reference_inverse * (poseAt(fire) * q);
      pcl::PointXYZI p;
      p.x = q.x();
      p.y = q.y();
      p.z = q.z();
      p.intensity = static_cast<float>(remission / sensor.intensity_scale);
      scan.cloud.push_back(p);
      scan.labels.push_back(encodePanoptic(tag.semantic, tag.instance));
    }
  }
  scan.cloud.width = static_cast<std::uint32_t>(scan.cloud.size());
  scan.cloud.height = 1;
  scan.cloud.is_dense = true;
  return scan;
}

}  // namespace pcl_smac::sim
