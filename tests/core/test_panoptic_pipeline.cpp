#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/core/eval/panoptic_evaluator.h"
#include "pcl_smac/core/pipeline/oracle_backend.h"
#include "pcl_smac/core/pipeline/panoptic_pipeline.h"
#include "pcl_smac/core/stage_observer.h"
#include "test_support.h"

using namespace pcl_smac;
using pcl_smac_test::polarPoint;

namespace {

// A small scene on the HDL-64 image: road (raw 40) around the sensor, two cars (raw 10,
// instances 1 and 2) 7 m apart and a person (raw 30, instance 3) between them.
using Scene = pcl_smac_test::LabelledScan;

Scene smallScene() {
  Scene s;
  const auto add = [&](double r, double az, double el, std::uint32_t label) { s.add(r, az, el, label); };
  for (double az = -180; az < 180; az += 0.5)
    for (double el = -24; el <= -16; el += 0.8) add(1.73 / std::sin(-el * M_PI / 180.0), az, el, 40);
  // Car surfaces: a patch of the image at 10 m, 20 degrees wide and 8 degrees tall.
  for (double az = 10; az <= 30; az += 0.18)
    for (double el = -8; el <= 0; el += 0.42) add(10.0 + 0.02 * (az - 20), az, el, encodePanoptic(10, 1));
  for (double az = 70; az <= 90; az += 0.18)
    for (double el = -8; el <= 0; el += 0.42) add(10.0, az, el, encodePanoptic(10, 2));
  for (double az = 49; az <= 51; az += 0.18)
    for (double el = -8; el <= 2; el += 0.42) add(9.0, az, el, encodePanoptic(30, 3));
  return s;
}

std::shared_ptr<GroundTruthOracleBackend> oracleFor(const Scene& s, const ClassConfig& cfg,
                                                    GroundTruthOracleBackend::Options o = {}) {
  return std::make_shared<GroundTruthOracleBackend>(s.cloud, s.labels, cfg, SensorParams::hdl64(), o);
}

}  // namespace

TEST(PanopticPipeline, OracleSceneGivesEveryObjectItsOwnInstance) {
  const ClassConfig cfg = ClassConfig::loadDefault();
  const Scene s = smallScene();
  for (const std::string& backend : instanceBackendNames()) {
    PanopticParams p;
    p.instance.backend = backend;
    const PanopticPipeline pipeline(oracleFor(s, cfg), cfg, p);
    const PanopticResult r = pipeline.segment(s.cloud);
    ASSERT_EQ(r.labels.size(), s.cloud.size());
    EXPECT_EQ(r.instance_count, 3u) << backend;
    // The predicted instance of each ground-truth object is one id, different per object.
    std::map<std::uint32_t, std::set<std::uint32_t>> pred_of_gt;
    for (std::size_t i = 0; i < s.labels.size(); ++i) {
      EXPECT_EQ(semanticOf(r.labels[i]), semanticOf(s.labels[i])) << backend << " point " << i;
      if (instanceOf(s.labels[i]) == 0) {
        EXPECT_EQ(instanceOf(r.labels[i]), 0u);
      } else {
        pred_of_gt[instanceOf(s.labels[i])].insert(instanceOf(r.labels[i]));
      }
    }
    ASSERT_EQ(pred_of_gt.size(), 3u);
    std::set<std::uint32_t> used;
    for (const auto& [gt, preds] : pred_of_gt) {
      EXPECT_EQ(preds.size(), 1u) << backend << " gt " << gt;
      EXPECT_NE(*preds.begin(), 0u);
      used.insert(*preds.begin());
    }
    EXPECT_EQ(used.size(), 3u) << backend;
  }
}

TEST(PanopticPipeline, ZeroOffsetsStillSeparateDistantObjects) {
  const ClassConfig cfg = ClassConfig::loadDefault();
  const Scene s = smallScene();
  GroundTruthOracleBackend::Options o;
  o.offsets = false;
  PanopticParams p;
  p.instance.backend = "euclidean";
  const PanopticResult r = PanopticPipeline(oracleFor(s, cfg, o), cfg, p).segment(s.cloud);
  EXPECT_EQ(r.instance_count, 3u);
}

TEST(PanopticPipeline, MinPointsDissolvesSmallInstances) {
  const ClassConfig cfg = ClassConfig::loadDefault();
  const Scene s = smallScene();
  std::size_t person = 0;
  for (auto l : s.labels) person += instanceOf(l) == 3;
  PanopticParams p;
  p.min_points_per_instance = person + 1;
  const PanopticResult r = PanopticPipeline(oracleFor(s, cfg), cfg, p).segment(s.cloud);
  EXPECT_EQ(r.instance_count, 2u);
  for (std::size_t i = 0; i < s.labels.size(); ++i)
    if (instanceOf(s.labels[i]) == 3) {
      EXPECT_EQ(instanceOf(r.labels[i]), 0u);
      EXPECT_EQ(semanticOf(r.labels[i]), 30u);  // the class stays
    }
}

TEST(PanopticPipeline, NanPointsGetLabelZero) {
  const ClassConfig cfg = ClassConfig::loadDefault();
  Scene s = smallScene();
  pcl::PointXYZI nan;
  nan.x = nan.y = nan.z = std::numeric_limits<float>::quiet_NaN();
  s.cloud.insert(s.cloud.begin() + 5, nan);
  s.labels.insert(s.labels.begin() + 5, encodePanoptic(10, 1));
  const PanopticResult r = PanopticPipeline(oracleFor(s, cfg), cfg, PanopticParams()).segment(s.cloud);
  EXPECT_EQ(r.labels[5], 0u);
  EXPECT_EQ(semanticOf(r.labels[4]), 40u);
}

TEST(PanopticPipeline, StagesAlone) {
  const ClassConfig cfg = ClassConfig::loadDefault();
  const Scene s = smallScene();
  const RangeImage image = RangeProjection(SensorParams::hdl64()).project(s.cloud);
  const PixelPrediction pred = oracleFor(s, cfg)->predict(image);
  const Foreground fg = selectForeground(image, pred, cfg);
  // Every foreground pixel is a thing pixel and its shifted position is its object's centre.
  ASSERT_GT(fg.points.size(), 100u);
  for (std::size_t i = 0; i < fg.points.size(); ++i) {
    EXPECT_TRUE(cfg.isThing(fg.points.semantic[i]));
    EXPECT_EQ(pred.semantic[fg.pixels[i]], fg.points.semantic[i]);
  }
  const std::vector<std::uint32_t> ids(fg.points.size(), 7);
  const auto pix = instancesToPixels(image, fg, ids);
  EXPECT_EQ(pix[fg.pixels[0]], 7u);
  EXPECT_THROW(instancesToPixels(image, fg, {1}), Error);
  PixelPrediction bad = pred;
  bad.semantic.pop_back();
  EXPECT_THROW(selectForeground(image, bad, cfg), Error);
}

// The stage observer sees every stage of segment() in order, the SMAC back-end's inner
// stages only with SMAC (once per class group with per-class clustering), and the labels
// are those of a run without an observer.
TEST(PanopticPipeline, StageObserverSeesEveryStageInOrder) {
  const ClassConfig cfg = ClassConfig::loadDefault();
  const Scene s = smallScene();
  const auto run = [&](const std::string& backend, bool per_class, std::vector<std::string>& seen) {
    PanopticParams p;
    p.instance.backend = backend;
    p.instance.per_class = per_class;
    PanopticPipeline pipeline(oracleFor(s, cfg), cfg, p);
    const std::vector<std::uint32_t> plain = pipeline.segment(s.cloud).labels;
    pipeline.setStageObserver([&](const char* stage) { seen.emplace_back(stage); });
    EXPECT_EQ(pipeline.segment(s.cloud).labels, plain) << backend;
    pipeline.setStageObserver({});
    const std::size_t before = seen.size();
    pipeline.segment(s.cloud);
    EXPECT_EQ(seen.size(), before) << "an observer that was cleared was still called";
  };
  std::vector<std::string> smac, bfs, per_class;
  run("smac", false, smac);
  EXPECT_EQ(smac, (std::vector<std::string>{"projection", "network", "foreground", "bev_grid", "sma_mlp", "sma",
                                             "bfs", "instances", "back_projection", "voting"}));
  run("bfs", false, bfs);
  EXPECT_EQ(bfs, (std::vector<std::string>{"projection", "network", "foreground", "instances", "back_projection",
                                            "voting"}));
  run("smac", true, per_class);
  std::set<int> thing_classes;
  for (const auto l : s.labels)
    if (instanceOf(l) > 0) thing_classes.insert(cfg.toTrain(semanticOf(l)));
  EXPECT_EQ(static_cast<std::size_t>(std::count(per_class.begin(), per_class.end(), "bev_grid")),
            thing_classes.size());
  EXPECT_EQ(per_class.back(), "voting");
}

// Observers nest and come back: the inner scope's observer is called, then the outer's again.
TEST(PanopticPipeline, ScopedStageObserversNest) {
  std::vector<std::string> outer_seen, inner_seen;
  const StageObserver outer = [&](const char* stage) { outer_seen.emplace_back(stage); };
  const StageObserver inner = [&](const char* stage) { inner_seen.emplace_back(stage); };
  stageDone("before");
  {
    const ScopedStageObserver a(&outer);
    stageDone("a");
    {
      const ScopedStageObserver b(&inner);
      stageDone("b");
    }
    stageDone("c");
  }
  stageDone("after");
  EXPECT_EQ(outer_seen, (std::vector<std::string>{"a", "c"}));
  EXPECT_EQ(inner_seen, (std::vector<std::string>{"b"}));
}

TEST(PanopticPipeline, OracleChecksSizes) {
  const ClassConfig cfg = ClassConfig::loadDefault();
  const Scene s = smallScene();
  EXPECT_THROW(GroundTruthOracleBackend(s.cloud, {1, 2}, cfg, SensorParams::hdl64()), Error);
  Cloud other = s.cloud;
  other.push_back(polarPoint(5, 0, 0));
  EXPECT_THROW(PanopticPipeline(oracleFor(s, cfg), cfg, PanopticParams()).segment(other), Error);
  EXPECT_THROW(PanopticPipeline(nullptr, cfg, PanopticParams()), Error);
}

TEST(PanopticParams, YamlOverridesAndRejectsUnknownKeys) {
  const PanopticParams p = PanopticParams::parse(
      "backend: hdbscan\ncell_size: 0.3\nsma_kernel: 3\nbfs_radius: 1.5\nmin_points_per_instance: 20\n"
      "use_knn: false\nknn: {k: 7, window: 7, sigma: 1.0, cutoff: 2.0}\n"
      "hdbscan: {min_cluster_size: 12, min_samples: 4}\nmeanshift: {bandwidth: 1.2}\n",
      "test.yaml");
  EXPECT_EQ(p.instance.backend, "hdbscan");
  EXPECT_FLOAT_EQ(static_cast<float>(p.instance.sma.cell_size), 0.3f);
  EXPECT_EQ(p.instance.sma.kernel_size, 3);
  EXPECT_FLOAT_EQ(p.instance.bfs_radius, 1.5f);
  EXPECT_EQ(p.min_points_per_instance, 20u);
  EXPECT_FALSE(p.use_knn);
  EXPECT_EQ(p.knn.k, 7);
  EXPECT_FLOAT_EQ(p.knn.cutoff, 2.0f);
  EXPECT_EQ(p.instance.hdbscan.min_cluster_size, 12);
  EXPECT_EQ(p.instance.hdbscan.min_samples, 4);
  EXPECT_FLOAT_EQ(p.instance.mean_shift.bandwidth, 1.2f);
  try {
    PanopticParams::parse("bfs_raduis: 1\n", "bad.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("bfs_raduis"), std::string::npos);
  }
  EXPECT_THROW(PanopticParams::parse("knn: {k: many}\n", "t.yaml"), Error);
  EXPECT_THROW(PanopticParams::load("/nonexistent/params.yaml"), Error);
  EXPECT_DOUBLE_EQ(PanopticParams::parse("vote_min_share: 0.5\n", "t.yaml").vote_min_share, 0.5);
  EXPECT_DOUBLE_EQ(PanopticParams().vote_min_share, 0.0);
  try {
    PanopticParams::parse("vote_min_share: 2\n", "share.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("share.yaml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("vote_min_share"), std::string::npos);
  }
}

TEST(PanopticParams, BfsRadiusByClassFromYamlResolvedByName) {
  const PanopticParams p =
      PanopticParams::parse("bfs_radius: 0.8\nbfs_radius_by_class: {car: 1.25, person: 0.5}\n", "radii.yaml");
  EXPECT_EQ(p.instance.bfs_radius_by_class, (std::map<std::string, float>{{"car", 1.25f}, {"person", 0.5f}}));
  const ClassConfig classes = ClassConfig::loadDefault();
  const SmacParams smac = resolveSmacParams(p.instance, classes);
  EXPECT_FLOAT_EQ(smac.bfs.radius, 0.8f);
  EXPECT_EQ(smac.bfs.radius_by_class, (std::map<int, float>{{1, 1.25f}, {6, 0.5f}}));  // car 1, person 6
  // A stuff class or an unknown name is an error that names it and lists the thing classes.
  for (const char* bad : {"road", "bus"}) {
    PanopticParams q;
    q.instance.bfs_radius_by_class = {{bad, 1.0f}};
    try {
      resolveSmacParams(q.instance, classes);
      FAIL() << bad;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("'") + bad + "'"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("motorcyclist"), std::string::npos) << e.what();
    }
  }
  // bfs_radius alone: that radius for every class; with the map: both.
  EXPECT_TRUE(PanopticParams::parse("bfs_radius: 0.9\n", "t.yaml").instance.bfs_radius_by_class.empty());
  EXPECT_EQ(PanopticParams::parse("cell_size: 0.4\n", "t.yaml").instance.bfs_radius_by_class,
            InstanceParams::defaultBfsRadiusByClass());
  EXPECT_TRUE(PanopticParams::parse("bfs_radius_by_class: {}\n", "t.yaml").instance.bfs_radius_by_class.empty());
  EXPECT_THROW(PanopticParams::parse("bfs_radius_by_class: {car: far}\n", "t.yaml"), Error);
  EXPECT_THROW(PanopticParams::parse("bfs_radius_by_class: 1.0\n", "t.yaml"), Error);
}

TEST(PanopticParams, SmaKernelByClassFromYamlResolvedByName) {
  const PanopticParams p =
      PanopticParams::parse("sma_kernel: 5\nsma_kernel_by_class: {bicycle: 0, truck: 9}\n", "k.yaml");
  EXPECT_EQ(p.instance.sma_kernel_by_class, (std::map<std::string, int>{{"bicycle", 0}, {"truck", 9}}));
  const ClassConfig classes = ClassConfig::loadDefault();
  const SmacParams smac = resolveSmacParams(p.instance, classes);
  EXPECT_EQ(smac.kernel_size, 5);
  EXPECT_EQ(smac.kernel_by_class, (std::map<int, int>{{2, 0}, {4, 9}}));  // bicycle 2, truck 4
  // The default leaves bicycles out of SMA; resolved through the default class table.
  EXPECT_EQ(PanopticParams().instance.sma_kernel_by_class, (std::map<std::string, int>{{"bicycle", 0}}));
  EXPECT_EQ(resolveSmacParams(InstanceParams(), classes).kernel_by_class, (std::map<int, int>{{2, 0}}));
  // A stuff class is an error naming the key and the class.
  PanopticParams q;
  q.instance.sma_kernel_by_class = {{"road", 0}};
  try {
    resolveSmacParams(q.instance, classes);
    FAIL() << "road";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("sma_kernel_by_class: 'road'"), std::string::npos) << e.what();
  }
  // sma_kernel alone: that K for every class; other keys keep the default map.
  EXPECT_TRUE(PanopticParams::parse("sma_kernel: 7\n", "t.yaml").instance.sma_kernel_by_class.empty());
  EXPECT_EQ(PanopticParams::parse("bfs_radius: 0.9\n", "t.yaml").instance.sma_kernel_by_class,
            InstanceParams::defaultSmaKernelByClass());
  EXPECT_TRUE(PanopticParams::parse("sma_kernel_by_class: {}\n", "t.yaml").instance.sma_kernel_by_class.empty());
  EXPECT_THROW(PanopticParams::parse("sma_kernel_by_class: {car: wide}\n", "t.yaml"), Error);
  EXPECT_THROW(PanopticParams::parse("sma_kernel_by_class: 3\n", "t.yaml"), Error);
}

// On a real SemanticKITTI scan with the ground truth as "network", the instance step alone
// decides PQ-things; semantic IoU stays near 1 (only KNN smoothing changes classes).
TEST(PanopticPipeline, OracleOnRealScan) {
  PCL_SMAC_REQUIRE_SHARED(seq, "semantickitti/sequences/00");
  const ClassConfig cfg = ClassConfig::loadDefault();
  Cloud cloud;
  readBin(seq + "/velodyne/000000.bin", cloud);
  const auto gt = readLabels(seq + "/labels/000000.label", static_cast<long long>(cloud.size()));
  for (const std::string& backend : {std::string("smac"), std::string("bfs")}) {
    PanopticParams p;
    p.instance.backend = backend;
    const auto oracle = std::make_shared<GroundTruthOracleBackend>(cloud, gt, cfg, SensorParams::hdl64());
    const PanopticResult r = PanopticPipeline(oracle, cfg, p).segment(cloud);
    PanopticEvaluator eval(cfg);
    eval.addScan(r.labels, gt);
    const PanopticResults res = eval.results();
    EXPECT_GT(res.byName("car").pq, 0.9) << backend;
    for (const ClassScores& c : res.classes)
      if (c.sem_tp + c.sem_fn > 1000) {
        EXPECT_GT(c.iou, 0.85) << backend << " " << c.name;
      }
    std::printf("[ oracle %s ] PQ %.4f PQ-car %.4f mIoU %.4f instances %zu\n", backend.c_str(), res.pq,
                res.byName("car").pq, res.miou, r.instance_count);
  }
}

TEST(PanopticPipeline, KnnForLostPointsOnly) {
  // Many points per pixel (a coarse sensor): lost points vote as in the full KNN, pixel
  // winners keep their pixel's labels.
  const ClassConfig cfg = ClassConfig::loadDefault();
  Scene s = smallScene();
  // A building wall 20 m away behind the person (9 m): near the person's edges, wall
  // points that lost their pixel to the person are outvoted by wall neighbours.
  for (double az = 44; az <= 56; az += 0.18)
    for (double el = -8; el <= 2; el += 0.42) {
      s.cloud.push_back(polarPoint(20.0, az, el));
      s.labels.push_back(50);
    }
  SensorParams coarse = SensorParams::hdl64();
  coarse.height = 16;
  coarse.width = 256;
  const RangeImage image = RangeProjection(coarse).project(s.cloud);
  ASSERT_GT(image.lost_points.size(), 1000u);
  GroundTruthOracleBackend oracle(s.cloud, s.labels, cfg, coarse);
  const PixelPrediction pred = oracle.predict(image);
  std::vector<std::uint32_t> pixel_instance(image.pixelCount(), 0);
  for (std::size_t p = 0; p < image.pixelCount(); ++p)
    if (image.pixel_point[p] >= 0) pixel_instance[p] = instanceOf(s.labels[image.pixel_point[p]]);
  const KnnParams knn;
  const PointLabels all = labelPoints(image, s.cloud, pred.semantic, pixel_instance, true, knn, false);
  const PointLabels lost = labelPoints(image, s.cloud, pred.semantic, pixel_instance, true, knn, true);
  const PointLabels none = labelPoints(image, s.cloud, pred.semantic, pixel_instance, false, knn, true);
  std::vector<char> is_lost(s.cloud.size(), 0);
  for (const auto i : image.lost_points) is_lost[i] = 1;
  std::size_t changed = 0;
  for (std::size_t i = 0; i < s.cloud.size(); ++i) {
    if (is_lost[i]) {
      ASSERT_EQ(lost.semantic[i], all.semantic[i]);
      ASSERT_EQ(lost.instance[i], all.instance[i]);
      changed += lost.semantic[i] != none.semantic[i];
    } else {
      ASSERT_EQ(lost.semantic[i], none.semantic[i]);
      ASSERT_EQ(lost.instance[i], none.instance[i]);
    }
  }
  EXPECT_GT(changed, 0u);  // the vote does change some lost points' labels
}
