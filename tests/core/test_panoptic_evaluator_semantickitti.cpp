// PanopticEvaluator on the real SemanticKITTI frames of ../shared/data (skipped when
// absent), with predictions made by perturbing the ground truth. Expected figures come
// from formulas derived by hand for each perturbation and, for every class and mean, from
// the independent transcription of the reference in support/reference_panoptic_eval.h.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <random>
#include <set>

#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/eval/panoptic_evaluator.h"
#include "support/reference_panoptic_eval.h"

using namespace pcl_smac;
using pcl_smac_test::ReferencePanopticEval;
using pcl_smac_test::ReferenceScores;

namespace {

constexpr double kTol = 1e-12;
constexpr int kCarId = 1;
constexpr std::uint32_t kVegetation = 70, kTerrain = 72;

const ClassConfig& config() {
  static const ClassConfig c = ClassConfig::loadDefault();
  return c;
}

std::vector<std::vector<std::uint32_t>> loadFrames() {
  std::vector<std::vector<std::uint32_t>> frames;
  const std::string dir = std::string(PCL_SMAC_SHARED_DATA) + "/semantickitti/sequences/00/labels/";
  for (const char* name : {"000000", "000001", "000002"}) {
    const std::string path = dir + name + ".label";
    if (std::filesystem::exists(path)) frames.push_back(readLabels(path));
  }
  return frames;
}

#define LOAD_FRAMES_OR_SKIP(frames)                                                   \
  const auto frames = loadFrames();                                                   \
  if (frames.empty()) GTEST_SKIP() << "no SemanticKITTI frames in " PCL_SMAC_SHARED_DATA

// Points of each segment (full label) of a train class, in point order.
std::map<std::uint32_t, std::vector<std::size_t>> segmentsOf(const std::vector<std::uint32_t>& gt, int train_id) {
  std::map<std::uint32_t, std::vector<std::size_t>> out;
  for (std::size_t i = 0; i < gt.size(); ++i)
    if (config().toTrain(semanticOf(gt[i])) == train_id) out[gt[i]].push_back(i);
  return out;
}

PanopticResults evaluate(const std::vector<std::uint32_t>& pred, const std::vector<std::uint32_t>& gt) {
  PanopticEvaluator ev(config());
  ev.addScan(pred, gt);
  return ev.results();
}

ReferenceScores reference(const std::vector<std::uint32_t>& pred, const std::vector<std::uint32_t>& gt) {
  ReferencePanopticEval ref(config(), 50);
  ref.addLabels(pred, gt);
  return ref.scores();
}

void expectSameAsReference(const PanopticResults& r, const ReferenceScores& ref) {
  ASSERT_EQ(r.classes.size(), 19u);
  for (const auto& c : r.classes) {
    EXPECT_NEAR(c.pq, ref.pq.at(c.name), kTol) << c.name;
    EXPECT_NEAR(c.sq, ref.sq.at(c.name), kTol) << c.name;
    EXPECT_NEAR(c.rq, ref.rq.at(c.name), kTol) << c.name;
    EXPECT_NEAR(c.iou, ref.iou.at(c.name), kTol) << c.name;
    EXPECT_EQ(c.tp, ref.tp.at(c.name)) << c.name;
    EXPECT_EQ(c.fp, ref.fp.at(c.name)) << c.name;
    EXPECT_EQ(c.fn, ref.fn.at(c.name)) << c.name;
  }
  EXPECT_NEAR(r.pq, ref.pq_mean, kTol);
  EXPECT_NEAR(r.sq, ref.sq_mean, kTol);
  EXPECT_NEAR(r.rq, ref.rq_mean, kTol);
  EXPECT_NEAR(r.pq_dagger, ref.pq_dagger, kTol);
  EXPECT_NEAR(r.miou, ref.iou_mean, kTol);
  EXPECT_NEAR(r.pq_things, ref.pq_things, kTol);
  EXPECT_NEAR(r.sq_things, ref.sq_things, kTol);
  EXPECT_NEAR(r.rq_things, ref.rq_things, kTol);
  EXPECT_NEAR(r.pq_stuff, ref.pq_stuff, kTol);
  EXPECT_NEAR(r.sq_stuff, ref.sq_stuff, kTol);
  EXPECT_NEAR(r.rq_stuff, ref.rq_stuff, kTol);
}

// Expected car figures when each predicted car is a subset of its ground-truth car (the
// rest predicted unlabeled): IoU = kept / area, a match iff above 0.5.
struct CarExpectation {
  long long tp = 0, fp = 0, fn = 0;
  double iou_sum = 0;
  long long kept_points = 0, gt_points = 0;
};

CarExpectation dropFromEachCar(const std::vector<std::uint32_t>& gt, double fraction, std::vector<std::uint32_t>& pred) {
  pred = gt;
  CarExpectation e;
  for (const auto& [label, points] : segmentsOf(gt, kCarId)) {
    const auto area = static_cast<long long>(points.size());
    const auto dropped = static_cast<long long>(fraction * static_cast<double>(area));
    for (long long k = area - dropped; k < area; ++k) pred[points[static_cast<std::size_t>(k)]] = 0;
    const long long kept = area - dropped;
    const double iou = static_cast<double>(kept) / static_cast<double>(area);
    if (iou > 0.5) {
      ++e.tp;
      e.iou_sum += iou;
    } else {
      e.fn += area >= 50;
      e.fp += kept >= 50;
    }
    e.kept_points += kept;
    e.gt_points += area;
  }
  return e;
}

TEST(PanopticEvaluatorSemanticKitti, PerfectPredictionScoresOneOnEveryPresentClass) {
  LOAD_FRAMES_OR_SKIP(frames);
  for (const auto& gt : frames) {
    std::set<int> present;
    for (std::uint32_t l : gt) {
      const int t = config().toTrain(semanticOf(l));
      if (!config().isIgnored(t)) present.insert(t);
    }
    const auto r = evaluate(gt, gt);
    for (const auto& c : r.classes) {
      EXPECT_EQ(c.pq, present.count(c.train_id) ? 1.0 : 0.0) << c.name;
      EXPECT_EQ(c.iou, present.count(c.train_id) ? 1.0 : 0.0) << c.name;
      EXPECT_EQ(c.fp + c.fn, 0) << c.name;
    }
    EXPECT_NEAR(r.pq, static_cast<double>(present.size()) / 19, kTol);
    EXPECT_NEAR(r.miou, static_cast<double>(present.size()) / 19, kTol);
    // 13 cars, and road split in raw 40 and 60 (two segments).
    EXPECT_EQ(r.byName("car").tp, 13);
    EXPECT_EQ(r.byName("road").tp, 2);
    expectSameAsReference(r, reference(gt, gt));
  }
}

TEST(PanopticEvaluatorSemanticKitti, DroppingPointsFromInstances) {
  LOAD_FRAMES_OR_SKIP(frames);
  for (const double fraction : {0.4, 0.7}) {
    for (const auto& gt : frames) {
      std::vector<std::uint32_t> pred;
      const CarExpectation e = dropFromEachCar(gt, fraction, pred);
      const auto r = evaluate(pred, gt);
      const auto& car = r.byName("car");
      EXPECT_EQ(car.tp, e.tp) << fraction;
      EXPECT_EQ(car.fp, e.fp) << fraction;
      EXPECT_EQ(car.fn, e.fn) << fraction;
      EXPECT_NEAR(car.sq, e.tp ? e.iou_sum / static_cast<double>(e.tp) : 0.0, kTol);
      EXPECT_NEAR(car.rq, e.tp ? e.tp / (e.tp + 0.5 * e.fp + 0.5 * e.fn) : 0.0, kTol);
      EXPECT_NEAR(car.iou, static_cast<double>(e.kept_points) / static_cast<double>(e.gt_points), kTol);
      if (fraction < 0.5) {
        EXPECT_EQ(car.tp, 13);
      } else {
        EXPECT_LT(car.tp, 13);
      }
      expectSameAsReference(r, reference(pred, gt));
    }
  }
}

TEST(PanopticEvaluatorSemanticKitti, MergingTwoCars) {
  LOAD_FRAMES_OR_SKIP(frames);
  for (const auto& gt : frames) {
    std::vector<std::pair<std::size_t, std::uint32_t>> by_size;  // (area, label)
    const auto cars = segmentsOf(gt, kCarId);
    for (const auto& [label, points] : cars) by_size.emplace_back(points.size(), label);
    std::sort(by_size.rbegin(), by_size.rend());
    const auto [a, label_a] = by_size[0];
    const auto [b, label_b] = by_size[1];
    std::vector<std::uint32_t> pred = gt;
    for (std::size_t i : cars.at(label_b)) pred[i] = label_a;
    const auto r = evaluate(pred, gt);
    const auto& car = r.byName("car");
    const auto n = static_cast<long long>(cars.size());
    // The merged prediction matches A iff a / (a + b) > 0.5; B is then a miss.
    ASSERT_GT(a, b);
    EXPECT_EQ(car.tp, n - 1);
    EXPECT_EQ(car.fn, b >= 50 ? 1 : 0);
    EXPECT_EQ(car.fp, 0);
    EXPECT_NEAR(car.iou_sum, static_cast<double>(n - 2) + static_cast<double>(a) / static_cast<double>(a + b), 1e-9);
    EXPECT_DOUBLE_EQ(car.iou, 1.0);
    expectSameAsReference(r, reference(pred, gt));
  }
}

TEST(PanopticEvaluatorSemanticKitti, SplittingOneCar) {
  LOAD_FRAMES_OR_SKIP(frames);
  for (const auto& gt : frames) {
    const auto cars = segmentsOf(gt, kCarId);
    std::uint32_t largest = 0;
    std::size_t a = 0;
    for (const auto& [label, points] : cars)
      if (points.size() > a) {
        a = points.size();
        largest = label;
      }
    const std::uint32_t new_label = encodePanoptic(semanticOf(largest), 4000);
    ASSERT_EQ(cars.count(new_label), 0u);
    std::vector<std::uint32_t> pred = gt;
    const std::size_t moved = a * 2 / 5;  // the last 40 % of its points become a new car
    for (std::size_t k = a - moved; k < a; ++k) pred[cars.at(largest)[k]] = new_label;
    const auto r = evaluate(pred, gt);
    const auto& car = r.byName("car");
    const auto n = static_cast<long long>(cars.size());
    EXPECT_EQ(car.tp, n);
    EXPECT_EQ(car.fp, moved >= 50 ? 1 : 0);
    EXPECT_EQ(car.fn, 0);
    EXPECT_NEAR(car.iou_sum, static_cast<double>(n - 1) + static_cast<double>(a - moved) / static_cast<double>(a), 1e-9);
    EXPECT_DOUBLE_EQ(car.iou, 1.0);
    expectSameAsReference(r, reference(pred, gt));
  }
}

TEST(PanopticEvaluatorSemanticKitti, RelabellingAStuffRegion) {
  LOAD_FRAMES_OR_SKIP(frames);
  for (const auto& gt : frames) {
    std::vector<std::size_t> vegetation;
    long long terrain = 0;
    for (std::size_t i = 0; i < gt.size(); ++i) {
      ASSERT_TRUE(semanticOf(gt[i]) != kVegetation || gt[i] == kVegetation);  // one segment each
      ASSERT_TRUE(semanticOf(gt[i]) != kTerrain || gt[i] == kTerrain);
      if (gt[i] == kVegetation) vegetation.push_back(i);
      terrain += gt[i] == kTerrain;
    }
    const auto v = static_cast<long long>(vegetation.size());
    const long long moved = v * 3 / 10;  // the first 30 % of the vegetation predicted terrain
    std::vector<std::uint32_t> pred = gt;
    for (long long k = 0; k < moved; ++k) pred[vegetation[static_cast<std::size_t>(k)]] = kTerrain;
    const auto r = evaluate(pred, gt);
    const double veg_iou = static_cast<double>(v - moved) / static_cast<double>(v);
    const double terrain_iou = static_cast<double>(terrain) / static_cast<double>(terrain + moved);
    const auto& veg = r.byName("vegetation");
    const auto& ter = r.byName("terrain");
    EXPECT_EQ(veg.tp, 1);
    EXPECT_NEAR(veg.pq, veg_iou, kTol);
    EXPECT_NEAR(veg.iou, veg_iou, kTol);
    EXPECT_NEAR(ter.iou, terrain_iou, kTol);
    if (terrain_iou > 0.5) {
      EXPECT_EQ(ter.tp, 1);
      EXPECT_NEAR(ter.pq, terrain_iou, kTol);
    } else {
      EXPECT_EQ(ter.tp, 0);
      EXPECT_EQ(ter.fn, terrain >= 50 ? 1 : 0);
      EXPECT_EQ(ter.fp, 1);
      EXPECT_EQ(ter.pq, 0.0);
    }
    expectSameAsReference(r, reference(pred, gt));
  }
}

std::vector<std::uint32_t> noisy(const std::vector<std::uint32_t>& gt, unsigned seed, double rate) {
  std::vector<std::uint32_t> raw_ids;
  for (const auto& kv : config().learningMap()) raw_ids.push_back(kv.first);
  std::mt19937 rng(seed);
  std::bernoulli_distribution flip(rate);
  std::uniform_int_distribution<std::size_t> pick(0, raw_ids.size() - 1);
  std::uniform_int_distribution<std::uint32_t> instance(0, 3);
  std::vector<std::uint32_t> pred = gt;
  for (auto& l : pred)
    if (flip(rng)) l = encodePanoptic(raw_ids[pick(rng)], instance(rng));
  return pred;
}

TEST(PanopticEvaluatorSemanticKitti, RandomNoiseMatchesTheReferenceTranscription) {
  LOAD_FRAMES_OR_SKIP(frames);
  unsigned seed = 1;
  for (const double rate : {0.05, 0.3}) {
    for (const auto& gt : frames) {
      const auto pred = noisy(gt, seed++, rate);
      const auto r = evaluate(pred, gt);
      expectSameAsReference(r, reference(pred, gt));
      EXPECT_LT(r.byName("car").iou, 1.0);
      EXPECT_GT(r.pq, 0.0);
    }
  }
}

TEST(PanopticEvaluatorSemanticKitti, AccumulatedOverFramesAndPerturbations) {
  LOAD_FRAMES_OR_SKIP(frames);
  PanopticEvaluator ev(config());
  ReferencePanopticEval ref(config(), 50);
  unsigned seed = 100;
  for (const auto& gt : frames) {
    std::vector<std::uint32_t> dropped;
    dropFromEachCar(gt, 0.7, dropped);
    for (const auto& pred : {gt, dropped, noisy(gt, seed++, 0.1)}) {
      ev.addScan(pred, gt);
      ref.addLabels(pred, gt);
    }
  }
  EXPECT_EQ(ev.scanCount(), static_cast<long long>(3 * frames.size()));
  expectSameAsReference(ev.results(), ref.scores());
}

}  // namespace
