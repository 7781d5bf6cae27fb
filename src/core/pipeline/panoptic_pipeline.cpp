#include "pcl_smac/core/pipeline/panoptic_pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <unordered_map>

#include "pcl_smac/core/error.h"
#include "pcl_smac/core/stage_observer.h"
#include "pcl_smac/core/pipeline/voting.h"

namespace pcl_smac {
namespace {

double msSince(std::chrono::steady_clock::time_point& t) {
  const auto now = std::chrono::steady_clock::now();
  const double ms = std::chrono::duration<double, std::milli>(now - t).count();
  t = now;
  return ms;
}

void checkPrediction(const RangeImage& image, const PixelPrediction& p) {
  const std::size_t n = image.pixelCount();
  if (p.height != image.height || p.width != image.width || p.semantic.size() != n || p.offset_xy.size() != 2 * n ||
      p.features.size() != n * static_cast<std::size_t>(std::max(p.feature_dim, 0)))
    throw Error("semantic backend returned a prediction that does not match the " + std::to_string(image.height) +
                " x " + std::to_string(image.width) + " range image");
}

}  // namespace

Foreground selectForeground(const RangeImage& image, const PixelPrediction& prediction, const ClassConfig& classes) {
  checkPrediction(image, prediction);
  Foreground fg;
  fg.points.feature_dim = prediction.feature_dim;
  const std::size_t F = static_cast<std::size_t>(prediction.feature_dim);
  for (std::size_t p = 0; p < image.pixelCount(); ++p) {
    if (image.pixel_point[p] < 0) continue;
    const int cls = prediction.semantic[p];
    if (cls <= 0 || cls >= classes.numClasses() || !classes.isThing(cls)) continue;
    const float x = image.xyz[3 * p], y = image.xyz[3 * p + 1], z = image.xyz[3 * p + 2];
    fg.points.push(x + prediction.offset_xy[2 * p], y + prediction.offset_xy[2 * p + 1], x, y, z, cls,
                   F > 0 ? &prediction.features[p * F] : nullptr);
    fg.pixels.push_back(static_cast<std::int32_t>(p));
  }
  return fg;
}

std::vector<std::uint32_t> instancesToPixels(const RangeImage& image, const Foreground& foreground,
                                             const std::vector<std::uint32_t>& ids) {
  if (ids.size() != foreground.pixels.size()) throw Error("instancesToPixels: one id per foreground point expected");
  std::vector<std::uint32_t> out(image.pixelCount(), 0);
  for (std::size_t i = 0; i < ids.size(); ++i) out[foreground.pixels[i]] = ids[i];
  return out;
}

PointLabels labelPoints(const RangeImage& image, const Cloud& cloud, const std::vector<int>& pixel_semantic,
                        const std::vector<std::uint32_t>& pixel_instance, bool use_knn, const KnnParams& knn,
                        bool lost_only, int threads) {
  const std::size_t P = image.pixelCount();
  if (pixel_semantic.size() != P || pixel_instance.size() != P)
    throw Error("labelPoints: per-pixel labels do not match the range image");
  // Joint (class, instance) ids: 0 for class 0 (never voted, as in RangeNet++), 1.. otherwise,
  // looked up in a dense (class, instance) table.
  int max_class = 0;
  std::uint32_t max_instance = 0;
  for (std::size_t p = 0; p < P; ++p) {
    if (image.pixel_point[p] < 0) continue;
    max_class = std::max(max_class, pixel_semantic[p]);
    max_instance = std::max(max_instance, pixel_instance[p]);
  }
  const std::size_t stride = static_cast<std::size_t>(max_instance) + 1;
  std::vector<int> joint_of((static_cast<std::size_t>(max_class) + 1) * stride, -1);
  std::vector<std::pair<int, std::uint32_t>> pairs{{0, 0}};
  std::vector<int> joint(P, 0);
  for (std::size_t p = 0; p < P; ++p) {
    const int cls = image.pixel_point[p] >= 0 ? pixel_semantic[p] : 0;
    if (cls <= 0) continue;
    int& id = joint_of[static_cast<std::size_t>(cls) * stride + pixel_instance[p]];
    if (id < 0) {
      id = static_cast<int>(pairs.size());
      pairs.emplace_back(cls, pixel_instance[p]);
    }
    joint[p] = id;
  }
  std::vector<int> point_joint = pixelLookupLabels(image, joint);
  if (use_knn && pairs.size() > 1) {
    if (!lost_only) {
      point_joint = knnLabelTransfer(image, cloud, joint, static_cast<int>(pairs.size()), knn, threads);
    } else if (!image.lost_points.empty()) {
      // The KNN vote for the points that lost their pixel only: an image view with the
      // same ranges in which every other point is "skipped".
      RangeImage lost;
      lost.height = image.height;
      lost.width = image.width;
      lost.range = image.range;
      lost.point_pixel.assign(image.point_pixel.size(), -1);
      for (const std::int32_t i : image.lost_points) lost.point_pixel[i] = image.point_pixel[i];
      const std::vector<int> voted = knnLabelTransfer(lost, cloud, joint, static_cast<int>(pairs.size()), knn, threads);
      for (const std::int32_t i : image.lost_points) point_joint[i] = voted[i];
    }
  }
  PointLabels out;
  out.semantic.resize(point_joint.size());
  out.instance.resize(point_joint.size());
  for (std::size_t i = 0; i < point_joint.size(); ++i) {
    out.semantic[i] = pairs[point_joint[i]].first;
    out.instance[i] = pairs[point_joint[i]].second;
  }
  return out;
}

std::vector<std::uint32_t> encodeLabels(const PointLabels& labels, const ClassConfig& classes) {
  std::vector<std::uint32_t> out(labels.semantic.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (labels.instance[i] > 0xFFFFu) throw Error("encodeLabels: more than 65535 instances in one scan");
    out[i] = encodePanoptic(classes.toRaw(labels.semantic[i]), labels.instance[i]);
  }
  return out;
}

PanopticPipeline::PanopticPipeline(std::shared_ptr<SemanticBackend> backend, ClassConfig classes,
                                   PanopticParams params)
    : PanopticPipeline(backend, std::move(classes), std::move(params),
                       backend ? backend->sensor() : SensorParams()) {}

PanopticPipeline::PanopticPipeline(std::shared_ptr<SemanticBackend> backend, ClassConfig classes,
                                   PanopticParams params, const SensorParams& sensor)
    : backend_(std::move(backend)),
      classes_(std::move(classes)),
      params_(std::move(params)),
      projection_(sensor),
      instances_(makeInstanceBackend(params_.instance, classes_)) {
  if (!backend_) throw Error("PanopticPipeline: no semantic backend");
}

PanopticResult PanopticPipeline::segment(const Cloud& cloud) const {
  const ScopedStageObserver observing(&observer_);
  PanopticResult r;
  auto t = std::chrono::steady_clock::now();
  const RangeImage image = projection_.project(cloud, threads_);                          // range view
  r.projection_ms = msSince(t);
  stageDone("projection");
  const PixelPrediction prediction = backend_->predict(image);                            // semantics, offsets
  r.network_ms = msSince(t);
  stageDone("network");
  finish(cloud, image, prediction, r, t);
  return r;
}

std::vector<PanopticResult> PanopticPipeline::segmentBatch(const std::vector<const Cloud*>& clouds) const {
  std::vector<PanopticResult> results(clouds.size());
  if (clouds.empty()) return results;
  const ScopedStageObserver observing(&observer_);
  auto t = std::chrono::steady_clock::now();
  std::vector<RangeImage> images;
  images.reserve(clouds.size());
  for (const Cloud* cloud : clouds) images.push_back(projection_.project(*cloud, threads_));
  const double projection_ms = msSince(t);
  stageDone("projection");
  std::vector<const RangeImage*> views;
  for (const auto& image : images) views.push_back(&image);
  const std::vector<PixelPrediction> predictions = backend_->predictBatch(views);
  if (predictions.size() != images.size())
    throw Error("semantic backend returned " + std::to_string(predictions.size()) + " predictions for " +
                std::to_string(images.size()) + " range images");
  const double network_ms = msSince(t);
  stageDone("network");
  for (std::size_t i = 0; i < clouds.size(); ++i) {
    results[i].projection_ms = projection_ms;
    results[i].network_ms = network_ms;
    auto ti = std::chrono::steady_clock::now();
    finish(*clouds[i], images[i], predictions[i], results[i], ti);
  }
  return results;
}

void PanopticPipeline::finish(const Cloud& cloud, const RangeImage& image, const PixelPrediction& prediction,
                              PanopticResult& r, std::chrono::steady_clock::time_point& t) const {
  const Foreground fg = selectForeground(image, prediction, classes_);                    // P_th shifted -> P_s
  stageDone("foreground");
  SmaAttention attention;
  if (backend_->hasSmaHead())
    attention = [this](const std::vector<float>& f, std::size_t n) { return backend_->smaAttentionLogits(f, n); };
  const std::vector<std::uint32_t> ids =                                                  // BEV -> SMA -> BFS
      clusterForeground(*instances_, fg.points, attention, params_.instance.per_class);
  r.instance_ms = msSince(t);
  stageDone("instances");
  const std::vector<std::uint32_t> pixel_instance = instancesToPixels(image, fg, ids);    // back to pixels
  r.points = labelPoints(image, cloud, prediction.semantic, pixel_instance, params_.use_knn, params_.knn,  // every point
                         params_.knn_lost_points_only, threads_);
  stageDone("back_projection");
  r.instance_count = removeSmallInstances(r.points.instance, params_.min_points_per_instance);
  majorityVote(r.points.semantic, r.points.instance, params_.vote_min_share);             // fusion
  r.labels = encodeLabels(r.points, classes_);                                            // raw | inst << 16
  r.labelling_ms = msSince(t);
  stageDone("voting");
  r.foreground_pixels = fg.pixels.size();
}

void PanopticPipeline::setNumberOfThreads(int threads) {
  threads_ = std::max(0, threads);
  backend_->setNumberOfThreads(threads_);
}

std::size_t PanopticPipeline::estimateBatchBytes(std::size_t batch, std::size_t points) const {
  const SensorParams& s = projection_.sensor();
  const std::size_t pixels = static_cast<std::size_t>(s.height) * static_cast<std::size_t>(s.width);
  // Per pixel: the range image (6 input channels, range, xyz, remission: 11 floats, and
  // the winning point's index) and the prediction (class, 2 offsets, F features; F taken
  // as 64, above every preset). Per point: the cloud (PointXYZI, 32 bytes), its pixel and
  // lost-point entries, the foreground arrays (shifted xy, xyz, F features), the KNN
  // labels, the per-point labels and the encoded output.
  constexpr std::size_t kFeatures = 64;
  const std::size_t per_pixel = 11 * 4 + 4 + (4 + 8 + 4 * kFeatures);
  const std::size_t per_point = 32 + 8 + (5 + kFeatures) * 4 + 16 + 8 + 4;
  const std::size_t per_scan = pixels * per_pixel + points * per_point;
  return batch * per_scan + backend_->estimateBatchBytes(batch, s.height, s.width);
}

}  // namespace pcl_smac
