#include <random>

#include <gtest/gtest.h>

#include "pcl_smac/core/io/data_paths.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/core/range/knn.h"
#include "test_support.h"

using namespace pcl_smac;
using pcl_smac_test::polarPoint;

namespace {

SensorParams tinySensor() {
  SensorParams s;
  s.height = 4;
  s.width = 8;
  s.fov_up_deg = 10.0;
  s.fov_down_deg = -30.0;
  return s;
}
double az(int c) { return 157.5 - 45.0 * c; }
double el(int r) { return 5.0 - 10.0 * r; }

}  // namespace

// Pixels (row 1): col 3 = C (5.45 m, label 2), col 4 = A (5.0 m, label 1), col 5 = E (5.55 m,
// label 2); row 0 col 4 = D (10 m, label 3). B (5.5 m) lost pixel (1,4) to A.
// With k = 3, window 3: B's nearest are its own centre (label 1), C and E (label 2): 2 wins,
// where the plain lookup gives 1. D is too far (> cutoff) to vote for its neighbours.
TEST(Knn, RangeWeightedVoteOverridesTheWinnersLabel) {
  Cloud c;
  c.push_back(polarPoint(5.0, az(4), el(1)));   // 0 A
  c.push_back(polarPoint(5.5, az(4), el(1)));   // 1 B
  c.push_back(polarPoint(5.45, az(3), el(1)));  // 2 C
  c.push_back(polarPoint(5.55, az(5), el(1)));  // 3 E
  c.push_back(polarPoint(10.0, az(4), el(0)));  // 4 D
  const RangeImage img = RangeProjection(tinySensor()).project(c);
  ASSERT_EQ(img.lost_points, std::vector<std::int32_t>{1});
  std::vector<int> pixel_labels(img.pixelCount(), 0);
  pixel_labels[img.point_pixel[0]] = 1;
  pixel_labels[img.point_pixel[2]] = 2;
  pixel_labels[img.point_pixel[3]] = 2;
  pixel_labels[img.point_pixel[4]] = 3;

  EXPECT_EQ(pixelLookupLabels(img, pixel_labels), (std::vector<int>{1, 1, 2, 2, 3}));
  KnnParams p;
  p.k = 3;
  p.window = 3;
  p.cutoff = 1.0f;
  const auto knn = knnLabelTransfer(img, c, pixel_labels, 4, p);
  EXPECT_EQ(knn[1], 2);
  // A (5.0 m): own 1, C at 0.45*(1-G) and E at 0.55*(1-G) vote 2 -> 2 as well.
  EXPECT_EQ(knn[0], 2);
  // D (10 m) has no neighbour within the cutoff except itself: keeps 3.
  EXPECT_EQ(knn[4], 3);

  p.cutoff = 0.01f;  // only the centres vote now
  const auto strict = knnLabelTransfer(img, c, pixel_labels, 4, p);
  EXPECT_EQ(strict, (std::vector<int>{1, 1, 2, 2, 3}));
}

TEST(Knn, PointWithoutVotesKeepsItsPixelLabelNotClassOne) {
  Cloud c;
  c.push_back(polarPoint(5.0, az(4), el(1)));
  const RangeImage img = RangeProjection(tinySensor()).project(c);
  std::vector<int> pixel_labels(img.pixelCount(), 0);  // the pixel itself is unlabelled
  KnnParams p;
  p.k = 3;
  p.window = 3;
  EXPECT_EQ(knnLabelTransfer(img, c, pixel_labels, 4, p), std::vector<int>{0});
}

TEST(Knn, SkippedPointsGetZeroAndBadParametersThrow) {
  Cloud c;
  c.push_back(polarPoint(5.0, az(4), el(1)));
  pcl::PointXYZI origin;
  origin.x = origin.y = origin.z = 0;
  c.push_back(origin);
  const RangeImage img = RangeProjection(tinySensor()).project(c);
  std::vector<int> pixel_labels(img.pixelCount(), 2);
  EXPECT_EQ(knnLabelTransfer(img, c, pixel_labels, 4), (std::vector<int>{2, 0}));
  EXPECT_EQ(pixelLookupLabels(img, pixel_labels), (std::vector<int>{2, 0}));
  KnnParams bad;
  bad.window = 4;
  EXPECT_THROW(knnLabelTransfer(img, c, pixel_labels, 4, bad), Error);
  EXPECT_THROW(knnLabelTransfer(img, c, std::vector<int>(3), 4), Error);
}

namespace {

// Pixel labels with many joint ids (the pipeline votes on (class, instance) pairs).
std::vector<int> patchLabels(const RangeImage& img, int labels, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> pick(0, labels - 1);
  std::vector<int> out(img.pixelCount(), 0);
  // Patches of 7 x 11 pixels, so windows see label borders as well as uniform areas.
  std::vector<int> patch((img.height / 7 + 1) * (img.width / 11 + 1));
  for (int& p : patch) p = pick(rng);
  for (int r = 0; r < img.height; ++r)
    for (int c = 0; c < img.width; ++c)
      if (img.occupied(r, c)) out[img.index(r, c)] = patch[(r / 7) * (img.width / 11 + 1) + c / 11];
  return out;
}

}  // namespace

// The fast vote against the reference implementation on a full HDL-64E scan (the bundled
// simulated one: always present), with SalsaNext's and CENet's parameters, 1 and 2 threads.
TEST(Knn, FastPathGivesTheReferenceLabelsOnAFullScan) {
  Cloud cloud;
  readBin(dataFile("samples/sim_hdl64.bin"), cloud);
  const RangeImage img = RangeProjection(SensorParams::hdl64()).project(cloud);
  ASSERT_GT(img.lost_points.size(), 1000u);
  const std::vector<int> labels = patchLabels(img, 60, 3);
  KnnParams cenet;
  cenet.k = 7;
  cenet.window = 7;
  cenet.cutoff = 2.0f;
  for (const KnnParams& p : {KnnParams(), cenet}) {
    const std::vector<int> reference = knnLabelTransferReference(img, cloud, labels, 60, p);
    EXPECT_EQ(knnLabelTransfer(img, cloud, labels, 60, p, 1), reference) << "k " << p.k;
    EXPECT_EQ(knnLabelTransfer(img, cloud, labels, 60, p, 2), reference) << "k " << p.k;
    // The vote changes labels (the comparison is not between two pixel lookups).
    EXPECT_NE(reference, pixelLookupLabels(img, labels));
  }
}

// Every neighbour at exactly the point's range: all distances tie, so which k neighbours
// vote is decided the reference's way.
TEST(Knn, FastPathBreaksDistanceTiesAsTheReference) {
  RangeImage img;
  img.height = 6;
  img.width = 9;
  img.range.assign(img.pixelCount(), 5.0f);
  img.pixel_point.resize(img.pixelCount());
  Cloud cloud;
  for (std::size_t q = 0; q < img.pixelCount(); ++q) {
    pcl::PointXYZI p;
    p.x = 3.0f;  // range exactly 5
    p.y = 4.0f;
    p.z = 0.0f;
    cloud.push_back(p);
    img.pixel_point[q] = static_cast<std::int32_t>(q);
    img.point_pixel.push_back(static_cast<std::int32_t>(q));
  }
  std::mt19937 rng(5);
  std::vector<int> labels(img.pixelCount());
  for (int& l : labels) l = std::uniform_int_distribution<int>(1, 4)(rng);
  for (const int k : {1, 3, 5, 9}) {
    KnnParams p;
    p.k = k;
    p.window = 3;
    EXPECT_EQ(knnLabelTransfer(img, cloud, labels, 5, p, 1), knnLabelTransferReference(img, cloud, labels, 5, p))
        << "k " << k;
  }
}
