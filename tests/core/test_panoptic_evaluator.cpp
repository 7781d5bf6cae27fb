// PanopticEvaluator: the reference's golden case, one test per rule of
// EVALUATION.md section 3, errors, merging and threads.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <thread>

#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/eval/panoptic_evaluator.h"

using pcl_smac::ClassConfig;
using pcl_smac::encodePanoptic;
using pcl_smac::PanopticEvaluator;
using pcl_smac::PanopticEvaluatorOptions;
using pcl_smac::PanopticResults;

namespace {

constexpr double kTol = 1e-12;

// The reference self-test's classes: 0 ignore, 1 grass, 2 sky, 3 person, 4 dog.
ClassConfig goldenConfig() {
  return ClassConfig::parse(R"(
labels: {0: ignore, 1: grass, 2: sky, 3: person, 4: dog}
learning_map: {0: 0, 1: 1, 2: 2, 3: 3, 4: 4}
learning_map_inv: {0: 0, 1: 1, 2: 2, 3: 3, 4: 4}
learning_ignore: {0: true, 1: false, 2: false, 3: false, 4: false}
things: [3, 4]
)",
                            "golden.yaml");
}

struct TrainScan {
  std::vector<int> pred_class, gt_class;
  std::vector<std::uint32_t> pred_inst, gt_inst;
  void add(int n, int pc, std::uint32_t pi, int gc, std::uint32_t gi) {
    for (int i = 0; i < n; ++i) {
      pred_class.push_back(pc);
      pred_inst.push_back(pi);
      gt_class.push_back(gc);
      gt_inst.push_back(gi);
    }
  }
};

// The golden case of EVALUATION.md, point for point.
TrainScan goldenScan() {
  TrainScan s;
  s.add(50, 0, 0, 0, 0);    // ignored
  s.add(40, 1, 0, 1, 0);    // grass predicted grass
  s.add(10, 2, 0, 1, 0);    // grass predicted sky
  s.add(40, 2, 0, 2, 0);    // sky predicted sky
  s.add(10, 1, 0, 2, 0);    // sky predicted grass
  s.add(50, 3, 35, 4, 22);  // a dog predicted as a person
  s.add(150, 3, 8, 3, 33);  // three persons in gt, two predicted
  s.add(50, 3, 8, 3, 42);
  s.add(100, 3, 95, 3, 11);
  return s;
}

// `times`: how many copies of the golden scan were added (counts scale, ratios stay).
void expectGolden(const PanopticResults& r, long long times = 1) {
  EXPECT_NEAR(r.pq, 0.47916666666666663, kTol);
  EXPECT_NEAR(r.sq, 0.5520833333333333, kTol);
  EXPECT_NEAR(r.rq, 0.6666666666666666, kTol);
  EXPECT_NEAR(r.miou, 0.5476190476190476, kTol);
  ASSERT_EQ(r.classes.size(), 4u);
  const double pq[] = {2.0 / 3, 2.0 / 3, 0.875 * 2.0 / 3, 0};
  const double sq[] = {2.0 / 3, 2.0 / 3, 0.875, 0};
  const double rq[] = {1, 1, 2.0 / 3, 0};
  const double iou[] = {2.0 / 3, 2.0 / 3, 300.0 / 350.0, 0};
  const char* names[] = {"grass", "sky", "person", "dog"};
  for (int k = 0; k < 4; ++k) {
    const auto& c = r.byTrainId(k + 1);
    EXPECT_EQ(c.name, names[k]);
    EXPECT_NEAR(c.pq, pq[k], kTol) << names[k];
    EXPECT_NEAR(c.sq, sq[k], kTol) << names[k];
    EXPECT_NEAR(c.rq, rq[k], kTol) << names[k];
    EXPECT_NEAR(c.iou, iou[k], kTol) << names[k];
  }
  // Person: (8, 33) IoU 0.75 and (95, 11) IoU 1 match; 35 (on the dog) is FP, 42 FN.
  EXPECT_EQ(r.byName("person").tp, 2 * times);
  EXPECT_EQ(r.byName("person").fp, 1 * times);
  EXPECT_EQ(r.byName("person").fn, 1 * times);
  EXPECT_EQ(r.byName("dog").fn, 1 * times);
  // Things are person and dog, stuff grass and sky.
  EXPECT_NEAR(r.pq_things, (0.875 * 2.0 / 3) / 2, kTol);
  EXPECT_NEAR(r.sq_things, 0.875 / 2, kTol);
  EXPECT_NEAR(r.rq_things, (2.0 / 3) / 2, kTol);
  EXPECT_NEAR(r.pq_stuff, 2.0 / 3, kTol);
  EXPECT_NEAR(r.pq_dagger, (0.875 * 2.0 / 3 + 0 + 2.0 / 3 + 2.0 / 3) / 4, kTol);
}

TEST(PanopticEvaluatorGolden, TrainIdsMatchTheReferenceSelfTest) {
  PanopticEvaluatorOptions options;
  options.min_points = 1;
  PanopticEvaluator ev(goldenConfig(), options);
  const TrainScan s = goldenScan();
  ev.addTrainScan(s.pred_class, s.pred_inst, s.gt_class, s.gt_inst);
  expectGolden(ev.results());
}

TEST(PanopticEvaluatorGolden, RawLabelsMatchTheReferenceSelfTest) {
  PanopticEvaluatorOptions options;
  options.min_points = 1;
  PanopticEvaluator ev(goldenConfig(), options);
  const TrainScan s = goldenScan();
  std::vector<std::uint32_t> pred, gt;
  for (std::size_t i = 0; i < s.gt_class.size(); ++i) {
    pred.push_back(encodePanoptic(static_cast<std::uint32_t>(s.pred_class[i]), s.pred_inst[i]));
    gt.push_back(encodePanoptic(static_cast<std::uint32_t>(s.gt_class[i]), s.gt_inst[i]));
  }
  ev.addScan(pred, gt);
  expectGolden(ev.results());
  EXPECT_EQ(ev.results().points, 500);
}

TEST(PanopticEvaluatorGolden, LabelCloudsMatchTheReferenceSelfTest) {
  PanopticEvaluatorOptions options;
  options.min_points = 1;
  PanopticEvaluator ev(goldenConfig(), options);
  const TrainScan s = goldenScan();
  pcl_smac::LabelCloud pred, gt;
  for (std::size_t i = 0; i < s.gt_class.size(); ++i) {
    pcl::PointXYZL p;
    p.x = static_cast<float>(i);
    p.label = encodePanoptic(static_cast<std::uint32_t>(s.pred_class[i]), s.pred_inst[i]);
    pred.push_back(p);
    p.label = encodePanoptic(static_cast<std::uint32_t>(s.gt_class[i]), s.gt_inst[i]);
    gt.push_back(p);
  }
  ev.addScan(pred, gt);
  expectGolden(ev.results());
  gt.resize(10);
  EXPECT_THROW(ev.addScan(pred, gt), pcl_smac::Error);
}

TEST(PanopticEvaluatorGolden, PointOrderDoesNotMatter) {
  PanopticEvaluatorOptions options;
  options.min_points = 1;
  PanopticEvaluator ev(goldenConfig(), options);
  TrainScan s = goldenScan(), shuffled;
  // A fixed interleaving that breaks every run of equal labels.
  const std::size_t n = s.gt_class.size();
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = (k * 7919) % n;  // 7919 is prime and 500 = 2^2 5^3, so a permutation
    shuffled.add(1, s.pred_class[i], s.pred_inst[i], s.gt_class[i], s.gt_inst[i]);
  }
  ev.addTrainScan(shuffled.pred_class, shuffled.pred_inst, shuffled.gt_class, shuffled.gt_inst);
  expectGolden(ev.results());
}

// ---- Rules of section 3, on the SemanticKITTI class table ----

constexpr std::uint32_t kCar = 10, kMovingCar = 252, kRoad = 40, kLaneMarking = 60, kUnlabeled = 0,
                        kVegetation = 70;
constexpr int kCarId = 1, kRoadId = 9;

struct RawScan {
  std::vector<std::uint32_t> pred, gt;
  void add(int n, std::uint32_t p, std::uint32_t g) {
    pred.insert(pred.end(), n, p);
    gt.insert(gt.end(), n, g);
  }
};

PanopticResults evaluate(const RawScan& s, int min_points = 50) {
  PanopticEvaluatorOptions options;
  options.min_points = min_points;
  PanopticEvaluator ev(ClassConfig::loadDefault(), options);
  ev.addScan(s.pred, s.gt);
  return ev.results();
}

TEST(PanopticEvaluatorRules, IoUOfExactlyHalfIsNoMatch) {
  RawScan s;  // gt car of 100 points; the predicted car covers 50 of them, the rest is road
  s.add(50, encodePanoptic(kCar, 5), encodePanoptic(kCar, 1));
  s.add(50, kRoad, encodePanoptic(kCar, 1));
  const auto car = evaluate(s).byTrainId(kCarId);
  EXPECT_EQ(car.tp, 0);
  EXPECT_EQ(car.fn, 1);
  EXPECT_EQ(car.fp, 1);
  EXPECT_EQ(car.pq, 0.0);
}

TEST(PanopticEvaluatorRules, IoUJustAboveHalfMatches) {
  RawScan s;
  s.add(51, encodePanoptic(kCar, 5), encodePanoptic(kCar, 1));
  s.add(49, kRoad, encodePanoptic(kCar, 1));
  const auto car = evaluate(s).byTrainId(kCarId);
  EXPECT_EQ(car.tp, 1);
  EXPECT_EQ(car.fn, 0);
  EXPECT_EQ(car.fp, 0);
  EXPECT_NEAR(car.sq, 0.51, kTol);
  EXPECT_NEAR(car.pq, 0.51, kTol);
}

TEST(PanopticEvaluatorRules, UnmatchedGroundTruthBelowMinPointsIsIgnored) {
  RawScan s49, s50;  // a gt car predicted as road entirely: unmatched
  s49.add(49, kRoad, encodePanoptic(kCar, 1));
  s50.add(50, kRoad, encodePanoptic(kCar, 1));
  EXPECT_EQ(evaluate(s49).byTrainId(kCarId).fn, 0);
  EXPECT_EQ(evaluate(s50).byTrainId(kCarId).fn, 1);
}

TEST(PanopticEvaluatorRules, UnmatchedPredictionBelowMinPointsIsIgnored) {
  RawScan s49, s50;  // a predicted car on road ground truth: unmatched
  s49.add(49, encodePanoptic(kCar, 3), kRoad);
  s50.add(50, encodePanoptic(kCar, 3), kRoad);
  EXPECT_EQ(evaluate(s49).byTrainId(kCarId).fp, 0);
  EXPECT_EQ(evaluate(s50).byTrainId(kCarId).fp, 1);
  // The threshold is a parameter (nuScenes uses 15).
  EXPECT_EQ(evaluate(s49, 15).byTrainId(kCarId).fp, 1);
}

TEST(PanopticEvaluatorRules, TruePositivesNeedNoMinimumSize) {
  RawScan s;
  s.add(3, encodePanoptic(kCar, 9), encodePanoptic(kCar, 2));
  const auto car = evaluate(s).byTrainId(kCarId);
  EXPECT_EQ(car.tp, 1);
  EXPECT_DOUBLE_EQ(car.pq, 1.0);
}

TEST(PanopticEvaluatorRules, PredictionOverIgnoredGroundTruthKeepsIoUOne) {
  RawScan s;  // the predicted car is half on unlabeled ground truth
  s.add(100, encodePanoptic(kCar, 7), encodePanoptic(kCar, 1));
  s.add(100, encodePanoptic(kCar, 7), kUnlabeled);
  const auto r = evaluate(s);
  const auto car = r.byTrainId(kCarId);
  EXPECT_EQ(car.tp, 1);
  EXPECT_EQ(car.fp, 0);
  EXPECT_DOUBLE_EQ(car.sq, 1.0);
  EXPECT_DOUBLE_EQ(car.iou, 1.0);  // ignored ground-truth columns are zeroed too
}

TEST(PanopticEvaluatorRules, RoadAndLaneMarkingAreTwoSegments) {
  RawScan s;  // both map to road, but the full 32-bit labels differ
  s.add(100, kRoad, kRoad);
  s.add(100, kRoad, kLaneMarking);
  const auto road = evaluate(s).byTrainId(kRoadId);
  EXPECT_DOUBLE_EQ(road.iou, 1.0);  // semantically perfect...
  EXPECT_EQ(road.tp, 0);            // ...but each gt segment has IoU 100/200 = 0.5
  EXPECT_EQ(road.fn, 2);
  EXPECT_EQ(road.fp, 1);
}

TEST(PanopticEvaluatorRules, CarAndMovingCarWithOneInstanceAreTwoSegments) {
  RawScan s;
  s.add(60, encodePanoptic(kCar, 3), encodePanoptic(kCar, 3));
  s.add(60, encodePanoptic(kCar, 3), encodePanoptic(kMovingCar, 3));
  const auto car = evaluate(s).byTrainId(kCarId);
  EXPECT_EQ(car.tp, 0);
  EXPECT_EQ(car.fn, 2);
  EXPECT_EQ(car.fp, 1);
}

TEST(PanopticEvaluatorRules, ClassesAbsentFromTheSplitScoreZeroAndCount) {
  RawScan s;
  s.add(80, encodePanoptic(kCar, 1), encodePanoptic(kCar, 1));
  const auto r = evaluate(s);
  ASSERT_EQ(r.classes.size(), 19u);
  EXPECT_DOUBLE_EQ(r.byTrainId(kCarId).pq, 1.0);
  for (const auto& c : r.classes)
    if (c.train_id != kCarId) {
      EXPECT_EQ(c.pq, 0.0) << c.name;
      EXPECT_EQ(c.iou, 0.0) << c.name;
    }
  EXPECT_NEAR(r.pq, 1.0 / 19, kTol);
  EXPECT_NEAR(r.miou, 1.0 / 19, kTol);
  EXPECT_NEAR(r.pq_things, 1.0 / 8, kTol);
  EXPECT_NEAR(r.pq_stuff, 0.0, kTol);
  EXPECT_NEAR(r.pq_dagger, 1.0 / 19, kTol);
}

TEST(PanopticEvaluatorRules, PredictedUnlabeledOnALabelledPointLowersIoU) {
  RawScan s;
  s.add(90, encodePanoptic(kCar, 1), encodePanoptic(kCar, 1));
  s.add(10, kUnlabeled, encodePanoptic(kCar, 1));  // a miss: counts as FN of car
  s.add(20, encodePanoptic(kCar, 1), kUnlabeled);  // car on ignored gt: not an FP
  const auto car = evaluate(s).byTrainId(kCarId);
  EXPECT_EQ(car.sem_tp, 90);
  EXPECT_EQ(car.sem_fn, 10);
  EXPECT_EQ(car.sem_fp, 0);
  EXPECT_NEAR(car.iou, 0.9, kTol);
  // Panoptic: pred area 90 (the 20 on ignored points dropped), gt 100 -> IoU 0.9.
  EXPECT_EQ(car.tp, 1);
  EXPECT_NEAR(car.sq, 0.9, kTol);
}

TEST(PanopticEvaluatorRules, PredictionOfAnotherClassIsSemanticFalsePositive) {
  RawScan s;
  s.add(100, kVegetation, kVegetation);
  s.add(25, kVegetation, kRoad);
  s.add(75, kRoad, kRoad);
  const auto r = evaluate(s);
  EXPECT_NEAR(r.byName("vegetation").iou, 100.0 / 125.0, kTol);
  EXPECT_NEAR(r.byName("road").iou, 75.0 / 100.0, kTol);
  EXPECT_NEAR(r.byName("vegetation").sq, 100.0 / 125.0, kTol);
  EXPECT_NEAR(r.byName("road").sq, 75.0 / 100.0, kTol);
}

// ---- Errors ----

TEST(PanopticEvaluatorErrors, SizeMismatchNamesBothInputs) {
  PanopticEvaluator ev(ClassConfig::loadDefault());
  try {
    ev.addScan(std::vector<std::uint32_t>(3, kRoad), std::vector<std::uint32_t>(4, kRoad), "p.label", "g.label");
    FAIL() << "no error";
  } catch (const pcl_smac::Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("p.label"), std::string::npos) << m;
    EXPECT_NE(m.find("g.label"), std::string::npos) << m;
    EXPECT_NE(m.find('3'), std::string::npos) << m;
  }
  EXPECT_EQ(ev.scanCount(), 0);
}

TEST(PanopticEvaluatorErrors, UnknownRawIdIsAnErrorNamingTheFileAndId) {
  PanopticEvaluator ev(ClassConfig::loadDefault());
  std::vector<std::uint32_t> pred(100, kRoad), gt(100, kRoad);
  pred[42] = encodePanoptic(400, 2);
  try {
    ev.addScan(pred, gt, "p.label", "g.label");
    FAIL() << "no error";
  } catch (const pcl_smac::UnknownRawIdError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("p.label"), std::string::npos) << m;
    EXPECT_NE(m.find("400"), std::string::npos) << m;
    EXPECT_NE(m.find("point 42"), std::string::npos) << m;
  }
  // An id below 359 that the map lacks (the reference silently makes it 0) is one too.
  pred[42] = kRoad;
  gt[7] = 2;
  EXPECT_THROW(ev.addScan(pred, gt, "p.label", "g.label"), pcl_smac::UnknownRawIdError);
  EXPECT_EQ(ev.scanCount(), 0);
  EXPECT_EQ(ev.results().points, 0);  // nothing half-accumulated
}

TEST(PanopticEvaluatorErrors, UnknownRawIdsCanBeMappedToUnlabeled) {
  PanopticEvaluatorOptions options;
  options.unknown_raw_ids = pcl_smac::UnknownRawIds::MapToUnlabeled;
  PanopticEvaluator ev(ClassConfig::loadDefault(), options);
  RawScan s;
  s.add(100, kRoad, kRoad);
  s.add(30, 2, kRoad);     // unknown prediction -> unlabeled: a semantic FN of road
  s.add(40, kRoad, 1000);  // unknown gt -> unlabeled: ignored
  ev.addScan(s.pred, s.gt);
  const auto road = ev.results().byName("road");
  EXPECT_NEAR(road.iou, 100.0 / 130.0, kTol);
  EXPECT_EQ(road.tp, 1);
  EXPECT_NEAR(road.sq, 100.0 / 130.0, kTol);
}

TEST(PanopticEvaluatorErrors, TrainScanChecksSizesAndClasses) {
  PanopticEvaluator ev(goldenConfig());
  EXPECT_THROW(ev.addTrainScan({1, 1}, {0, 0}, {1}, {0}), pcl_smac::Error);
  EXPECT_THROW(ev.addTrainScan({5}, {0}, {1}, {0}), pcl_smac::Error);
  EXPECT_THROW(ev.addTrainScan({1}, {0}, {-1}, {0}), pcl_smac::Error);
}

// ---- Accumulation, merging, threads ----

TEST(PanopticEvaluatorAccumulation, ScansAccumulateAcrossCalls) {
  PanopticEvaluatorOptions options;
  options.min_points = 1;
  PanopticEvaluator ev(goldenConfig(), options);
  const TrainScan s = goldenScan();
  ev.addTrainScan(s.pred_class, s.pred_inst, s.gt_class, s.gt_inst);
  ev.addTrainScan(s.pred_class, s.pred_inst, s.gt_class, s.gt_inst);
  const auto r = ev.results();
  EXPECT_EQ(r.scans, 2);
  EXPECT_EQ(r.byName("person").tp, 4);
  // Every count doubles, so every ratio stays.
  EXPECT_NEAR(r.pq, 0.47916666666666663, kTol);
  EXPECT_NEAR(r.miou, 0.5476190476190476, kTol);
  ev.reset();
  EXPECT_EQ(ev.results().scans, 0);
  EXPECT_EQ(ev.results().pq, 0.0);
}

TEST(PanopticEvaluatorAccumulation, MergeEqualsSequentialAndChecksCompatibility) {
  PanopticEvaluatorOptions options;
  options.min_points = 1;
  const TrainScan s = goldenScan();
  TrainScan other;  // a second, different scan
  other.add(70, 3, 1, 3, 1);
  other.add(30, 4, 2, 3, 1);
  other.add(60, 1, 0, 2, 0);
  PanopticEvaluator sequential(goldenConfig(), options), a(goldenConfig(), options), b(goldenConfig(), options);
  sequential.addTrainScan(s.pred_class, s.pred_inst, s.gt_class, s.gt_inst);
  sequential.addTrainScan(other.pred_class, other.pred_inst, other.gt_class, other.gt_inst);
  a.addTrainScan(s.pred_class, s.pred_inst, s.gt_class, s.gt_inst);
  b.addTrainScan(other.pred_class, other.pred_inst, other.gt_class, other.gt_inst);
  a.merge(b);
  const auto x = sequential.results(), y = a.results();
  EXPECT_EQ(a.confusion(), sequential.confusion());
  EXPECT_EQ(y.scans, 2);
  for (std::size_t k = 0; k < x.classes.size(); ++k) {
    EXPECT_EQ(x.classes[k].tp, y.classes[k].tp);
    EXPECT_EQ(x.classes[k].fp, y.classes[k].fp);
    EXPECT_EQ(x.classes[k].fn, y.classes[k].fn);
    EXPECT_NEAR(x.classes[k].pq, y.classes[k].pq, kTol);
  }
  EXPECT_NEAR(x.pq, y.pq, kTol);
  EXPECT_NE(x.pq, 0.47916666666666663);  // the second scan changed the figures

  PanopticEvaluator other_min(goldenConfig());  // min_points 50
  EXPECT_THROW(a.merge(other_min), pcl_smac::Error);
  PanopticEvaluator other_classes(ClassConfig::loadDefault(), options);
  EXPECT_THROW(a.merge(other_classes), pcl_smac::Error);
}

TEST(PanopticEvaluatorAccumulation, PerThreadEvaluatorsMergeToTheSequentialResult) {
  PanopticEvaluatorOptions options;
  options.min_points = 1;
  const ClassConfig config = goldenConfig();
  const TrainScan s = goldenScan();
  constexpr int kThreads = 4, kScansPerThread = 25;
  std::vector<PanopticEvaluator> per_thread(kThreads, PanopticEvaluator(config, options));
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      for (int k = 0; k < kScansPerThread; ++k)
        per_thread[t].addTrainScan(s.pred_class, s.pred_inst, s.gt_class, s.gt_inst);
    });
  for (auto& th : threads) th.join();
  PanopticEvaluator total(config, options);
  for (const auto& e : per_thread) total.merge(e);
  const auto r = total.results();
  EXPECT_EQ(r.scans, kThreads * kScansPerThread);
  expectGolden(r, kThreads * kScansPerThread);
}

TEST(PanopticEvaluatorAccumulation, IoUSumsAreExactAndOrderIndependent) {
  std::vector<double> ious;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.5, 1.0);
  for (int i = 0; i < 100000; ++i) ious.push_back(std::nextafter(u(rng), 2.0));
  ious.push_back(1.0);
  pcl_smac::detail::ExactIouSum forward, backward, halves[2];
  long double reference = 0;
  for (std::size_t i = 0; i < ious.size(); ++i) {
    forward.add(ious[i]);
    backward.add(ious[ious.size() - 1 - i]);
    halves[i % 2].add(ious[i]);
    reference += ious[i];
  }
  halves[1].add(halves[0]);
  EXPECT_EQ(forward.value(), backward.value());  // bit-identical in any order
  EXPECT_EQ(forward.value(), halves[1].value());
  EXPECT_NEAR(forward.value(), static_cast<double>(reference), 1e-9);
  // Beyond 2^11 = 2048 the low word carries into the high one.
  pcl_smac::detail::ExactIouSum ones;
  for (int i = 0; i < 5000; ++i) ones.add(1.0);
  EXPECT_EQ(ones.value(), 5000.0);
}

TEST(PanopticEvaluatorAccumulation, CopiesAreIndependent) {
  PanopticEvaluatorOptions options;
  options.min_points = 1;
  PanopticEvaluator a(goldenConfig(), options);
  const TrainScan s = goldenScan();
  a.addTrainScan(s.pred_class, s.pred_inst, s.gt_class, s.gt_inst);
  PanopticEvaluator b = a;
  b.addTrainScan(s.pred_class, s.pred_inst, s.gt_class, s.gt_inst);
  EXPECT_EQ(a.scanCount(), 1);
  EXPECT_EQ(b.scanCount(), 2);
}

}  // namespace
