#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>
#include <random>

#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/cluster/hdbscan.h"
#include "pcl_smac/core/cluster/instance_backends.h"
#include "pcl_smac/core/cluster/mean_shift.h"
#include "pcl_smac/core/bev/radius_bfs.h"
#include "pcl_smac/core/pipeline/voting.h"

using namespace pcl_smac;

namespace {

// Blobs of `per_blob` points uniformly in discs of radius 0.3 m, blob b centred at
// (5 b, 3 (b % 2)); points are generated blob by blob, so the expected instance of point
// i is i / per_blob + 1.
ForegroundPoints blobs(unsigned seed, int count, int per_blob, float radius = 0.3f) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  ForegroundPoints fg;
  for (int b = 0; b < count; ++b)
    for (int k = 0; k < per_blob; ++k) {
      const float r = radius * std::sqrt(u(rng)), a = 6.2831853f * u(rng);
      const float x = 5.0f * b + r * std::cos(a), y = 3.0f * (b % 2) + r * std::sin(a);
      fg.push(x, y, x + 0.7f, y - 0.4f, 0.5f * u(rng), 1 + b % 3);
    }
  return fg;
}

std::vector<std::uint32_t> expectedBlobs(int count, int per_blob) {
  std::vector<std::uint32_t> e;
  for (int b = 0; b < count; ++b) e.insert(e.end(), per_blob, static_cast<std::uint32_t>(b + 1));
  return e;
}

// The paper's settings for backend `name`: one BFS radius and one SMA kernel for every class.
InstanceParams paramsFor(const std::string& name) {
  InstanceParams p;
  p.backend = name;
  p.bfs_radius_by_class.clear();
  p.sma_kernel_by_class.clear();
  return p;
}

const ClassConfig& classes() {
  static const ClassConfig table = ClassConfig::loadDefault();  // train ids: car 1, bicycle 2
  return table;
}

std::unique_ptr<InstanceBackend> backendFor(const InstanceParams& p) { return makeInstanceBackend(p, classes()); }

BfsParams bfsParams(float radius, std::map<int, float> radius_by_class = {}) {
  BfsParams p;
  p.radius = radius;
  p.radius_by_class = std::move(radius_by_class);
  return p;
}

SmacParams smacParams(int kernel_size) {
  SmacParams p;
  p.kernel_size = kernel_size;
  return p;
}

}  // namespace

class EveryBackend : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryBackend, SeparatesWellSpacedBlobsExactly) {
  const auto backend = backendFor(paramsFor(GetParam()));
  EXPECT_EQ(backend->name(), GetParam());
  for (unsigned seed : {1u, 2u, 3u}) {
    const ForegroundPoints fg = blobs(seed, 5, 60);
    EXPECT_EQ(backend->cluster(fg), expectedBlobs(5, 60)) << "seed " << seed;
  }
}

TEST_P(EveryBackend, InterleavedOrderKeepsMembership) {
  // The same blobs with the points shuffled: the partition is the same, ids follow the
  // lowest index of each instance.
  const ForegroundPoints fg = blobs(4, 3, 40);
  std::vector<std::size_t> perm(fg.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), std::mt19937(9));
  ForegroundPoints sh;
  for (std::size_t i : perm)
    sh.push(fg.shifted_xy[2 * i], fg.shifted_xy[2 * i + 1], fg.xyz[3 * i], fg.xyz[3 * i + 1], fg.xyz[3 * i + 2],
            fg.semantic[i]);
  const auto ids = backendFor(paramsFor(GetParam()))->cluster(sh);
  std::map<std::uint32_t, std::uint32_t> blob_to_id;
  std::uint32_t next = 0;
  for (std::size_t k = 0; k < perm.size(); ++k) {
    const std::uint32_t blob = static_cast<std::uint32_t>(perm[k] / 40);
    auto [it, inserted] = blob_to_id.emplace(blob, next + 1);
    if (inserted) ++next;
    ASSERT_EQ(ids[k], it->second) << "point " << k;
  }
  EXPECT_EQ(next, 3u);
}

TEST_P(EveryBackend, EmptyInputGivesNoIds) {
  EXPECT_TRUE(backendFor(paramsFor(GetParam()))->cluster(ForegroundPoints()).empty());
}

TEST_P(EveryBackend, PerClassSplitsClassesThatOverlap) {
  // Two blobs, each holding two classes on top of each other: two instances
  // class-agnostic, four per class (ids by lowest index: blob 0 class 1, blob 0 class 6, ...).
  ForegroundPoints fg = blobs(5, 2, 80);
  for (std::size_t i = 0; i < fg.size(); ++i) fg.semantic[i] = i % 2 == 0 ? 1 : 6;
  const auto backend = backendFor(paramsFor(GetParam()));
  EXPECT_EQ(clusterForeground(*backend, fg, {}, false), expectedBlobs(2, 80));
  const auto apart = clusterForeground(*backend, fg, {}, true);
  for (std::size_t i = 0; i < fg.size(); ++i) EXPECT_EQ(apart[i], (i / 80) * 2 + (i % 2) + 1) << i;
}

INSTANTIATE_TEST_SUITE_P(InstanceBackends, EveryBackend,
                         ::testing::Values("smac", "bfs", "hdbscan", "meanshift", "euclidean"),
                         [](const auto& info) { return info.param; });

TEST(InstanceBackends, UnknownNameListsTheKnownOnes) {
  try {
    backendFor(paramsFor("dbscan"));
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("hdbscan"), std::string::npos);
  }
  InstanceParams p;
  p.sma.kernel_size = 0;
  EXPECT_THROW(backendFor(p), Error);
  p = InstanceParams();
  p.bfs_radius = 0;
  EXPECT_THROW(backendFor(p), Error);
}

TEST(InstanceBackends, SinglePoint) {
  ForegroundPoints fg;
  fg.push(1, 1, 1, 1, 0, 1);
  for (const char* name : {"smac", "bfs", "meanshift", "euclidean"})
    EXPECT_EQ(backendFor(paramsFor(name))->cluster(fg), std::vector<std::uint32_t>{1}) << name;
  // HDBSCAN: a single point is below min_cluster_size, so it is noise.
  EXPECT_EQ(backendFor(paramsFor("hdbscan"))->cluster(fg), std::vector<std::uint32_t>{0});
}

TEST(InstanceBackends, HdbscanLeavesIsolatedPointsAsNoise) {
  ForegroundPoints fg = blobs(6, 2, 50);
  fg.push(100, 100, 0, 0, 0, 1);
  fg.push(-100, 40, 0, 0, 0, 1);
  const auto ids = backendFor(paramsFor("hdbscan"))->cluster(fg);
  std::vector<std::uint32_t> want = expectedBlobs(2, 50);
  want.push_back(0);
  want.push_back(0);
  EXPECT_EQ(ids, want);
}

TEST(InstanceBackends, BfsRadiusDecidesTheLinks) {
  // Cells at x = 0.25, 1.25, 2.75 (cell size 0.5): gaps 1.0 and 1.5.
  ForegroundPoints fg;
  for (float x : {0.25f, 1.25f, 2.75f}) fg.push(x, 0.25f, x, 0, 0, 1);
  EXPECT_EQ(BfsBackend(bfsParams(0.9f)).cluster(fg, {}), (std::vector<std::uint32_t>{1, 2, 3}));
  EXPECT_EQ(BfsBackend(bfsParams(1.0f)).cluster(fg, {}), (std::vector<std::uint32_t>{1, 1, 2}));
  EXPECT_EQ(BfsBackend(bfsParams(1.5f)).cluster(fg, {}), (std::vector<std::uint32_t>{1, 1, 1}));
}

TEST(InstanceBackends, BfsRadiusByClassUsesTheSmallerRadiusOfTwoCells) {
  // Class 1 cells at x = 0.25 and 1.25, class 2 cells at 2.25 and 2.75 (gaps 1.0, 1.0, 0.5).
  ForegroundPoints fg;
  for (float x : {0.25f, 1.25f}) fg.push(x, 0.25f, x, 0, 0, 1);
  for (float x : {2.25f, 2.75f}) fg.push(x, 0.25f, x, 0, 0, 2);
  EXPECT_EQ(BfsBackend(bfsParams(1.0f)).cluster(fg, {}), (std::vector<std::uint32_t>{1, 1, 1, 1}));
  // Class 2 at 0.6 m: its cells stay linked to each other (0.5 apart) but not to class 1.
  EXPECT_EQ(BfsBackend(bfsParams(1.0f, {{2, 0.6f}})).cluster(fg, {}),
            (std::vector<std::uint32_t>{1, 1, 2, 2}));
  // Class 1 at 0.6 m and class 2 at the default: both gaps of 1.0 m now exceed a radius.
  EXPECT_EQ(BfsBackend(bfsParams(1.0f, {{1, 0.6f}})).cluster(fg, {}),
            (std::vector<std::uint32_t>{1, 2, 3, 3}));
  // The same through makeInstanceBackend, for SMAC with attention on the cell alone (K 1,
  // a dominant "C" logit: the attended positions are the cell means, as for BFS).
  const SmaAttention centre_only = [](const std::vector<float>&, std::size_t n) {
    std::vector<float> l(n * 5, 0.0f);
    for (std::size_t c = 0; c < n; ++c) l[c * 5 + 4] = 40.0f;
    return l;
  };
  InstanceParams p = paramsFor("smac");
  p.sma.kernel_size = 1;
  p.bfs_radius = 1.0f;
  EXPECT_EQ(backendFor(p)->cluster(fg, centre_only), (std::vector<std::uint32_t>{1, 1, 1, 1}));
  p.bfs_radius_by_class = {{"bicycle", 0.6f}};
  EXPECT_EQ(backendFor(p)->cluster(fg, centre_only), (std::vector<std::uint32_t>{1, 1, 2, 2}));
  p.bfs_radius_by_class = {{"bicycle", -1.0f}};
  EXPECT_THROW(backendFor(p), Error);
}

TEST(InstanceBackends, SmaKernelByClassLeavesAClassOutOfTheAttention) {
  // Two class-2 cells at x = 0.25 and 1.25 (1.0 m apart; BFS radius 0.75 m) and, 10 m away,
  // two class-1 cells with the same gap. With equal weights and K 7, each cell's S and C
  // windows hold both cells of its pair, so SMA moves each 0.2 m towards the other: 0.6 m
  // apart, linked. With K 0 (no attention) or K 1 (windows that stop short of the other
  // cell) for class 2, that pair stays two objects and the class-1 pair is still merged.
  ForegroundPoints fg;
  for (float x : {0.25f, 1.25f}) fg.push(x, 0.25f, x, 0, 0, 2);
  for (float x : {10.25f, 11.25f}) fg.push(x, 0.25f, x, 0, 0, 1);
  InstanceParams p = paramsFor("smac");
  p.bfs_radius = 0.75f;
  EXPECT_EQ(backendFor(p)->cluster(fg, {}), (std::vector<std::uint32_t>{1, 1, 2, 2}));
  p.sma_kernel_by_class = {{"bicycle", 0}};
  EXPECT_EQ(backendFor(p)->cluster(fg, {}), (std::vector<std::uint32_t>{1, 2, 3, 3}));
  p.sma_kernel_by_class = {{"bicycle", 1}};
  EXPECT_EQ(backendFor(p)->cluster(fg, {}), (std::vector<std::uint32_t>{1, 2, 3, 3}));
  p.sma_kernel_by_class = {{"car", 0}};
  EXPECT_EQ(backendFor(p)->cluster(fg, {}), (std::vector<std::uint32_t>{1, 1, 2, 3}));
  p.sma_kernel_by_class = {{"bicycle", -1}};
  EXPECT_THROW(backendFor(p), Error);
  p.sma_kernel_by_class = {{"bicycle", kMaxSmaKernel + 1}};
  EXPECT_THROW(backendFor(p), Error);
  // A class the table does not have, or one that is not a thing, is refused by name,
  // whichever backend runs.
  for (const char* backend : {"smac", "hdbscan"}) {
    p = paramsFor(backend);
    p.sma_kernel_by_class = {{"bicycles", 0}};
    EXPECT_THROW(backendFor(p), Error) << backend;
    p = paramsFor(backend);
    p.bfs_radius_by_class = {{"road", 1.0f}};
    EXPECT_THROW(backendFor(p), Error) << backend;
  }
}

TEST(InstanceBackends, CellRadiusFollowsTheMajorityClassOfItsPoints) {
  // A class-2 cell at x 0.25, 1.0 m from a cell whose first point is class 1 and whose two
  // others are class 2: that cell is class 2.
  ForegroundPoints fg;
  fg.push(0.25f, 0.25f, 0, 0, 0, 2);
  fg.push(1.2f, 0.25f, 0, 0, 0, 1);
  fg.push(1.25f, 0.25f, 0, 0, 0, 2);
  fg.push(1.3f, 0.25f, 0, 0, 0, 2);
  EXPECT_EQ(BfsBackend(bfsParams(1.0f, {{1, 0.6f}})).cluster(fg, {}),
            (std::vector<std::uint32_t>{1, 1, 1, 1}));
  EXPECT_EQ(BfsBackend(bfsParams(1.0f, {{2, 0.6f}})).cluster(fg, {}),
            (std::vector<std::uint32_t>{1, 2, 2, 2}));
  // The SMA kernel of a cell follows the same majority (cells in (y, x) order: x 0.25, then 1.25).
  const BevGrid grid(fg.shifted_xy, 0.5f);
  EXPECT_EQ(cellMajorityClass(grid, fg.semantic), (std::vector<int>{2, 2}));
  EXPECT_EQ(cellSmaKernels(grid, fg.semantic, 7, {{2, 0}}), (std::vector<int>{0, 0}));
  EXPECT_EQ(cellSmaKernels(grid, fg.semantic, 7, {{1, 0}}), (std::vector<int>{7, 7}));
}

TEST(InstanceBackends, SmaPullsAStragglerIntoItsObject) {
  // Cells along x at 0.25, 0.75, ..., 2.75 and one straggler 1.0 m beyond the last
  // (x = 3.75, cell 7). BFS with r = 0.75 splits the straggler off; SMA (K = 7, equal
  // weights) moves every cell towards the mean of its windows, which closes the gap.
  ForegroundPoints fg;
  for (float x : {0.25f, 0.75f, 1.25f, 1.75f, 2.25f, 2.75f, 3.75f}) fg.push(x, 0.25f, x, 0, 0, 1);
  const auto bfs = BfsBackend(bfsParams(0.75f)).cluster(fg, {});
  EXPECT_EQ(bfs.back(), 2u);
  const auto smac = SmacBackend(smacParams(7)).cluster(fg, {});
  EXPECT_EQ(smac, std::vector<std::uint32_t>(7, 1));
  // Attention that trusts only the cell itself (the centre window of K = 1 is the cell):
  // logits are passed through and a dominant "C" logit with K = 1 reproduces BFS.
  const SmaAttention centre_only = [](const std::vector<float>&, std::size_t n) {
    std::vector<float> l(n * 5, 0.0f);
    for (std::size_t c = 0; c < n; ++c) l[c * 5 + 4] = 40.0f;
    return l;
  };
  EXPECT_EQ(SmacBackend(smacParams(1)).cluster(fg, centre_only), bfs);
}

TEST(InstanceBackends, SmacPassesMeanCellFeaturesToAttention) {
  ForegroundPoints fg;
  fg.feature_dim = 2;
  const float f0[2] = {1, 2}, f1[2] = {3, 6}, f2[2] = {10, 10};
  fg.push(0.1f, 0.1f, 0, 0, 0, 1, f0);
  fg.push(0.2f, 0.2f, 0, 0, 0, 1, f1);
  fg.push(5.1f, 0.1f, 0, 0, 0, 1, f2);
  std::vector<float> seen;
  std::size_t seen_n = 0;
  const SmaAttention spy = [&](const std::vector<float>& f, std::size_t n) {
    seen = f;
    seen_n = n;
    return std::vector<float>(n * 5, 0.0f);
  };
  EXPECT_EQ(SmacBackend(smacParams(7)).cluster(fg, spy), (std::vector<std::uint32_t>{1, 1, 2}));
  EXPECT_EQ(seen_n, 2u);
  EXPECT_EQ(seen, (std::vector<float>{2, 4, 10, 10}));
}

TEST(RadiusBfs, ComponentsOfAChain) {
  const std::vector<float> xy{0, 0, 0.5f, 0, 1.0f, 0, 3, 0, -0.4f, 0.3f};
  EXPECT_EQ(radiusBfsComponents(xy, 0.5f), (std::vector<std::uint32_t>{1, 1, 1, 2, 1}));
  EXPECT_EQ(radiusBfsComponents(xy, 0.49f), (std::vector<std::uint32_t>{1, 2, 3, 4, 5}));
  EXPECT_THROW(radiusBfsComponents(xy, -1.0f), Error);
}

TEST(RadiusBfs, MatchesBruteForceOnRandomPoints) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-10.0f, 10.0f);
  std::vector<float> xy(2 * 500);
  for (auto& v : xy) v = u(rng);
  const float r = 0.6f;
  // Brute force: union-find over all pairs.
  std::vector<std::size_t> parent(500);
  std::iota(parent.begin(), parent.end(), 0);
  std::function<std::size_t(std::size_t)> find = [&](std::size_t x) { return parent[x] == x ? x : parent[x] = find(parent[x]); };
  for (std::size_t i = 0; i < 500; ++i)
    for (std::size_t j = i + 1; j < 500; ++j) {
      const float dx = xy[2 * i] - xy[2 * j], dy = xy[2 * i + 1] - xy[2 * j + 1];
      if (dx * dx + dy * dy <= r * r) parent[find(i)] = find(j);
    }
  std::vector<int> ref(500);
  for (std::size_t i = 0; i < 500; ++i) ref[i] = static_cast<int>(find(i));
  EXPECT_EQ(radiusBfsComponents(xy, r), renumberByFirstIndex(ref));
}

// fuzz_panoptic_params: bfs_radius 3.01e-30 put x / radius beyond int64 in the bucket index
// (UBSan: float-cast-overflow). Coincident positions still link, others do not.
TEST(RadiusBfs, TinyRadiusKeepsBucketIndicesInRange) {
  const std::vector<float> xy{1.0f, 2.0f, 1.0f, 2.0f, 1.5f, 2.0f, -3.0e5f, 7.0e5f};
  EXPECT_EQ(radiusBfsComponents(xy, 3.01e-30f), (std::vector<std::uint32_t>{1, 1, 2, 3}));
  EXPECT_EQ(radiusBfsComponents(xy, std::vector<float>{3.01e-30f, 1e-38f, 1.0f, 1.0f}),
            (std::vector<std::uint32_t>{1, 1, 2, 3}));
  // Buckets at the clamp: huge coordinates with a tiny radius, and a normal radius, agree.
  const std::vector<float> far{1e30f, 0.0f, 1e30f, 0.0f, -1e30f, 0.0f};
  EXPECT_EQ(radiusBfsComponents(far, 1e-20f), (std::vector<std::uint32_t>{1, 1, 2}));
  EXPECT_EQ(radiusBfsComponents(far, 1.0f), (std::vector<std::uint32_t>{1, 1, 2}));
}

TEST(RadiusBfs, PerPositionRadiiLinkWithinTheSmaller) {
  // A (r 1.0) -- 0.8 m -- B (r 1.0) -- 0.6 m -- C (r 0.5).
  const std::vector<float> xy{0, 0, 0.8f, 0, 1.4f, 0};
  EXPECT_EQ(radiusBfsComponents(xy, std::vector<float>{1.0f, 1.0f, 0.5f}), (std::vector<std::uint32_t>{1, 1, 2}));
  EXPECT_EQ(radiusBfsComponents(xy, std::vector<float>{1.0f, 1.0f, 0.6f}), (std::vector<std::uint32_t>{1, 1, 1}));
  EXPECT_EQ(radiusBfsComponents(xy, std::vector<float>{0.7f, 1.0f, 1.0f}), (std::vector<std::uint32_t>{1, 2, 2}));
  EXPECT_THROW(radiusBfsComponents(xy, std::vector<float>{1.0f, 1.0f}), Error);
  EXPECT_THROW(radiusBfsComponents(xy, std::vector<float>{1.0f, 0.0f, 1.0f}), Error);
}

TEST(RadiusBfs, PerPositionRadiiMatchBruteForce) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-8.0f, 8.0f), ur(0.2f, 0.9f);
  const std::size_t n = 400;
  std::vector<float> xy(2 * n), radii(n);
  for (auto& v : xy) v = u(rng);
  for (auto& r : radii) r = ur(rng);
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  std::function<std::size_t(std::size_t)> find = [&](std::size_t x) { return parent[x] == x ? x : parent[x] = find(parent[x]); };
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const float dx = xy[2 * i] - xy[2 * j], dy = xy[2 * i + 1] - xy[2 * j + 1], r = std::min(radii[i], radii[j]);
      if (dx * dx + dy * dy <= r * r) parent[find(i)] = find(j);
    }
  std::vector<int> ref(n);
  for (std::size_t i = 0; i < n; ++i) ref[i] = static_cast<int>(find(i));
  EXPECT_EQ(radiusBfsComponents(xy, radii), renumberByFirstIndex(ref));
}

TEST(MeanShift, ModesOfTwoGroups) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr c(new pcl::PointCloud<pcl::PointXYZ>);
  for (int i = 0; i < 10; ++i) c->push_back(pcl::PointXYZ(0.05f * i, 0, 0));
  for (int i = 0; i < 4; ++i) c->push_back(pcl::PointXYZ(3 + 0.05f * i, 0, 0));
  const auto labels = meanShift(c, MeanShiftParams{0.65f, 300, 1});
  for (int i = 0; i < 10; ++i) EXPECT_EQ(labels[i], 0);  // the larger group is mode 0
  for (int i = 10; i < 14; ++i) EXPECT_EQ(labels[i], 1);
  EXPECT_THROW(meanShift(c, MeanShiftParams{0.0f, 300, 1}), Error);
  // A bandwidth far below the coordinates' resolution: no mode holds a point, all noise.
  pcl::PointCloud<pcl::PointXYZ>::Ptr far(new pcl::PointCloud<pcl::PointXYZ>);
  far->push_back(pcl::PointXYZ(5, 5, 0));
  far->push_back(pcl::PointXYZ(6, 6, 0));
  EXPECT_EQ(meanShift(far, MeanShiftParams{1e-30f, 300, 1}), (std::vector<int>{-1, -1}));
}

TEST(Voting, MajorityClassPerInstance) {
  std::vector<int> sem{1, 1, 6, 1, 6, 6, 13, 4, 4};
  const std::vector<std::uint32_t> inst{1, 1, 1, 2, 2, 2, 0, 3, 3};
  majorityVote(sem, inst);
  EXPECT_EQ(sem, (std::vector<int>{1, 1, 1, 6, 6, 6, 13, 4, 4}));
  std::vector<int> tie{6, 1};
  majorityVote(tie, {1, 1});
  EXPECT_EQ(tie, (std::vector<int>{1, 1}));  // ties go to the lowest class id
  std::vector<int> bad{1};
  EXPECT_THROW(majorityVote(bad, {1, 1}), Error);
}

// With a minimum share, only instances whose majority class holds that share of their
// points are rewritten; the others keep every point's own class.
TEST(Voting, MinimumShareLeavesWeakMajoritiesAlone) {
  const std::vector<std::uint32_t> inst{1, 1, 1, 1, 2, 2, 2, 2, 2, 0};
  const std::vector<int> sem0{1, 1, 1, 6, 1, 1, 6, 6, 3, 13};  // instance 1: 3 of 4; instance 2: 2 of 5
  std::vector<int> sem = sem0;
  majorityVote(sem, inst, 0.5);
  EXPECT_EQ(sem, (std::vector<int>{1, 1, 1, 1, 1, 1, 6, 6, 3, 13}));
  sem = sem0;
  majorityVote(sem, inst, 0.8);  // 3 of 4 is below 0.8: nothing changes
  EXPECT_EQ(sem, sem0);
  sem = sem0;
  majorityVote(sem, inst, 0.0);  // the paper's vote: the lowest of the tied majority in instance 2
  EXPECT_EQ(sem, (std::vector<int>{1, 1, 1, 1, 1, 1, 1, 1, 1, 13}));
  EXPECT_THROW(majorityVote(sem, inst, 1.5), Error);
}

TEST(Voting, RemoveSmallInstancesRenumbers) {
  std::vector<std::uint32_t> inst{5, 5, 5, 9, 2, 2, 0, 2};
  EXPECT_EQ(removeSmallInstances(inst, 3), 2u);
  EXPECT_EQ(inst, (std::vector<std::uint32_t>{1, 1, 1, 0, 2, 2, 0, 2}));
}
