// HDBSCAN against a brute-force O(n^2) implementation written from the definitions:
// core distances by sorting all distances, the MST by Kruskal over all pairs, the
// cluster tree top-down by cutting MST edges from the longest, stability and EOM.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>
#include <random>

#include "pcl_smac/core/error.h"
#include "pcl_smac/core/cluster/hdbscan.h"
#include "pcl_smac/core/cluster/instance_backends.h"

using namespace pcl_smac;

namespace {

struct BruteResult {
  std::vector<int> labels;
  std::vector<double> core;
  double mst_weight = 0;
};

BruteResult bruteHdbscan(const std::vector<std::array<double, 3>>& p, int mcs, int min_samples, bool allow_single) {
  const std::size_t n = p.size();
  auto dist = [&](std::size_t a, std::size_t b) {
    double s = 0;
    for (int k = 0; k < 3; ++k) s += (p[a][k] - p[b][k]) * (p[a][k] - p[b][k]);
    return std::sqrt(s);
  };
  BruteResult r;
  r.core.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<double> d;
    for (std::size_t j = 0; j < n; ++j)
      if (j != i) d.push_back(dist(i, j));
    std::sort(d.begin(), d.end());
    r.core[i] = d[std::min<std::size_t>(min_samples, d.size()) - 1];
  }
  struct E { double w; std::size_t a, b; };
  std::vector<E> all;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) all.push_back({std::max({dist(i, j), r.core[i], r.core[j]}), i, j});
  // The same strict order as the library (weight, smaller end, larger end) makes the MST unique.
  auto less = [](const E& x, const E& y) {
    if (x.w != y.w) return x.w < y.w;
    if (std::min(x.a, x.b) != std::min(y.a, y.b)) return std::min(x.a, x.b) < std::min(y.a, y.b);
    return std::max(x.a, x.b) < std::max(y.a, y.b);
  };
  std::sort(all.begin(), all.end(), less);
  std::vector<std::size_t> uf(n);
  std::iota(uf.begin(), uf.end(), 0);
  std::function<std::size_t(std::size_t)> find = [&](std::size_t x) { return uf[x] == x ? x : uf[x] = find(uf[x]); };
  std::vector<E> mst;
  for (const E& e : all)
    if (find(e.a) != find(e.b)) {
      uf[find(e.a)] = find(e.b);
      mst.push_back(e);
      r.mst_weight += e.w;
    }
  // Top-down: a cluster is a set of points and the MST edges among them.
  struct Node {
    double birth = 0;
    double stability = 0;
    std::vector<int> children;
    std::vector<std::size_t> fell;
    std::vector<double> fell_lambda;
  };
  auto newNode = [](double birth) { Node x; x.birth = birth; return x; };
  std::vector<Node> nodes;
  auto lambdaOf = [](double w) { return 1.0 / std::max(w, 1e-12); };
  std::function<void(int, std::vector<std::size_t>, std::vector<E>)> grow =
      [&](int id, std::vector<std::size_t> pts, std::vector<E> edges) {
        std::sort(edges.begin(), edges.end(), less);
        while (!edges.empty()) {
          const E cut = edges.back();
          edges.pop_back();
          const double lambda = lambdaOf(cut.w);
          // Component of cut.a without the cut edge.
          std::map<std::size_t, std::vector<std::size_t>> adj;
          for (const E& e : edges) { adj[e.a].push_back(e.b); adj[e.b].push_back(e.a); }
          std::vector<std::size_t> side{cut.a};
          std::map<std::size_t, bool> seen{{cut.a, true}};
          for (std::size_t q = 0; q < side.size(); ++q)
            for (std::size_t nb : adj[side[q]]) if (!seen[nb]) { seen[nb] = true; side.push_back(nb); }
          std::vector<std::size_t> a_pts, b_pts;
          for (std::size_t x : pts) (seen.count(x) ? a_pts : b_pts).push_back(x);
          std::vector<E> a_edges, b_edges;
          for (const E& e : edges) (seen.count(e.a) ? a_edges : b_edges).push_back(e);
          const bool a_big = a_pts.size() >= static_cast<std::size_t>(mcs);
          const bool b_big = b_pts.size() >= static_cast<std::size_t>(mcs);
          Node& me = nodes[id];
          if (a_big && b_big) {
            me.stability += (lambda - me.birth) * static_cast<double>(pts.size());
            for (auto* part : {&a_pts, &b_pts}) {
              nodes.push_back(newNode(lambda));
              const int child = static_cast<int>(nodes.size()) - 1;
              nodes[id].children.push_back(child);
              grow(child, *part, part == &a_pts ? a_edges : b_edges);
            }
            return;
          }
          // Small sides fall out of this cluster.
          for (auto* part : {&a_pts, &b_pts})
            if (part->size() < static_cast<std::size_t>(mcs) || (!a_big && !b_big))
              for (std::size_t x : *part) {
                nodes[id].stability += lambda - nodes[id].birth;
                nodes[id].fell.push_back(x);
                nodes[id].fell_lambda.push_back(lambda);
              }
          if (!a_big && !b_big) return;
          if (a_big) { pts = a_pts; edges = a_edges; } else { pts = b_pts; edges = b_edges; }
        }
        for (std::size_t x : pts) {  // a lone point (n = 1)
          nodes[id].fell.push_back(x);
          nodes[id].fell_lambda.push_back(0.0);
        }
      };
  std::vector<std::size_t> everyone(n);
  std::iota(everyone.begin(), everyone.end(), 0);
  nodes.push_back(newNode(0.0));
  grow(0, everyone, mst);
  // EOM, bottom-up.
  std::vector<char> selected(nodes.size(), 0);
  std::function<double(int)> eom = [&](int id) {
    double sub = 0;
    for (int c : nodes[id].children) sub += eom(c);
    if (id == 0 && !allow_single) return sub;
    if (sub > nodes[id].stability) return sub;
    selected[id] = 1;
    std::function<void(int)> clear = [&](int x) { for (int c : nodes[x].children) { selected[c] = 0; clear(c); } };
    clear(id);
    return nodes[id].stability;
  };
  eom(0);
  std::vector<int> parent(nodes.size(), -1);
  for (std::size_t i = 0; i < nodes.size(); ++i) for (int c : nodes[i].children) parent[c] = static_cast<int>(i);
  r.labels.assign(n, -1);
  // The root, when selected (allow_single_cluster), keeps only the points that leave it
  // no earlier than anything else does (hdbscan's do_labelling).
  double root_last = 0;
  for (double l : nodes[0].fell_lambda) root_last = std::max(root_last, l);
  for (int c : nodes[0].children) root_last = std::max(root_last, nodes[c].birth);
  for (std::size_t id = 0; id < nodes.size(); ++id)
    for (std::size_t k = 0; k < nodes[id].fell.size(); ++k) {
      int c = static_cast<int>(id);
      while (c > 0 && !selected[c]) c = parent[c];
      if (c > 0) r.labels[nodes[id].fell[k]] = c;
      else if (selected[0] && nodes[id].fell_lambda[k] >= root_last) r.labels[nodes[id].fell[k]] = 0;
    }
  return r;
}

pcl::PointCloud<pcl::PointXYZ>::Ptr toCloud(const std::vector<std::array<double, 3>>& p) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr c(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& q : p) c->push_back(pcl::PointXYZ(static_cast<float>(q[0]), static_cast<float>(q[1]), static_cast<float>(q[2])));
  return c;
}

// Gaussian blobs of different sizes and spreads plus uniform noise, in float precision
// (what the KD-tree sees).
std::vector<std::array<double, 3>> scene(unsigned seed, bool flat) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> g(0.0f, 1.0f);
  std::uniform_real_distribution<float> u(-8.0f, 8.0f);
  std::vector<std::array<double, 3>> p;
  const int sizes[] = {40, 25, 60, 15};
  const float spread[] = {0.4f, 0.25f, 0.7f, 0.2f};
  for (int b = 0; b < 4; ++b) {
    const float cx = u(rng), cy = u(rng), cz = flat ? 0.0f : u(rng) * 0.2f;
    for (int k = 0; k < sizes[b]; ++k)
      p.push_back({cx + spread[b] * g(rng), cy + spread[b] * g(rng), flat ? 0.0f : cz + spread[b] * g(rng)});
  }
  for (int k = 0; k < 20; ++k) p.push_back({u(rng), u(rng), flat ? 0.0f : u(rng) * 0.2f});
  for (auto& q : p)
    for (auto& v : q) v = static_cast<float>(v);
  return p;
}

}  // namespace

TEST(Hdbscan, MatchesBruteForceOnRandomScenes) {
  int compared = 0, with_clusters = 0;
  for (unsigned seed = 1; seed <= 8; ++seed)
    for (bool flat : {true, false})
      for (auto [mcs, ms] : {std::pair{5, -1}, std::pair{10, 5}, std::pair{15, 3}}) {
        const auto pts = scene(seed, flat);
        const HdbscanResult fast = hdbscan(toCloud(pts), HdbscanParams{mcs, ms, false});
        const BruteResult ref = bruteHdbscan(pts, mcs, ms > 0 ? ms : mcs, false);
        ASSERT_EQ(fast.core_distances.size(), ref.core.size());
        for (std::size_t i = 0; i < ref.core.size(); ++i) ASSERT_NEAR(fast.core_distances[i], ref.core[i], 1e-5);
        EXPECT_EQ(renumberByFirstIndex(fast.labels), renumberByFirstIndex(ref.labels))
            << "seed " << seed << " flat " << flat << " mcs " << mcs << " min_samples " << ms;
        ++compared;
        if (*std::max_element(ref.labels.begin(), ref.labels.end()) >= 0) ++with_clusters;
      }
  EXPECT_EQ(compared, 48);
  EXPECT_GT(with_clusters, 40);  // the scenes do have clusters to find
}

TEST(Hdbscan, AllowSingleCluster) {
  // One Gaussian blob: without allow_single_cluster the root cannot be chosen; with it the
  // root may be, and then (as hdbscan's do_labelling) only the points that stay in it to
  // the end are labelled. Both settings agree with the brute force.
  std::vector<std::array<double, 3>> pts;
  std::mt19937 rng(5);
  std::normal_distribution<float> g(0.0f, 0.1f);
  for (int i = 0; i < 60; ++i) pts.push_back({g(rng), g(rng), 0.0});
  for (bool single : {false, true}) {
    const auto fast = hdbscan(toCloud(pts), HdbscanParams{10, 5, single});
    const auto ref = bruteHdbscan(pts, 10, 5, single);
    EXPECT_EQ(renumberByFirstIndex(fast.labels), renumberByFirstIndex(ref.labels)) << single;
  }
}

TEST(Hdbscan, DuplicatePointsStayFinite) {
  // Two groups of identical points (distance 0 inside each group).
  pcl::PointCloud<pcl::PointXYZ>::Ptr c(new pcl::PointCloud<pcl::PointXYZ>);
  for (int i = 0; i < 20; ++i) c->push_back(pcl::PointXYZ(0, 0, 0));
  for (int i = 0; i < 20; ++i) c->push_back(pcl::PointXYZ(4, 0, 0));
  const auto r = hdbscan(c, HdbscanParams{5, -1, false});
  for (const auto& row : r.condensed_tree) EXPECT_TRUE(std::isfinite(row.lambda));
  for (int i = 0; i < 40; ++i) EXPECT_EQ(r.labels[i], i < 20 ? 0 : 1);
}

TEST(Hdbscan, CondensedTreeFromAKnownMst) {
  // Chain 0-1-2 (weights 1, 1) and 3-4-5 (1, 1), joined by a weight-4 edge 2-3; mcs 3:
  // the root splits at lambda 1/4 into {0,1,2} and {3,4,5}, both selected.
  std::vector<MstEdge> e{{0, 1, 1.0}, {1, 2, 1.0}, {3, 4, 1.0}, {4, 5, 1.0}, {2, 3, 4.0}};
  const auto r = hdbscanFromMst(6, e, HdbscanParams{3, -1, false});
  EXPECT_EQ(r.labels, (std::vector<int>{0, 0, 0, 1, 1, 1}));
  ASSERT_GE(r.condensed_tree.size(), 2u);
  EXPECT_EQ(r.condensed_tree[0].parent, 6u);
  EXPECT_DOUBLE_EQ(r.condensed_tree[0].lambda, 0.25);
  EXPECT_EQ(r.condensed_tree[0].child_size, 3u);
  EXPECT_THROW(hdbscanFromMst(6, {{0, 1, 1.0}}, HdbscanParams{3, -1, false}), Error);
  EXPECT_THROW(hdbscanFromMst(6, e, HdbscanParams{1, -1, false}), Error);
}

TEST(Hdbscan, SelectionEpsilonKeepsNearbySubclustersTogether) {
  // Two groups 0.1 apart inside one group, that one 5 away from a third:
  //   {0,1,2} -0.1- {3,4,5}  -5-  {6,7,8}
  std::vector<MstEdge> e{{0, 1, 0.01}, {1, 2, 0.01}, {3, 4, 0.01}, {4, 5, 0.01}, {2, 3, 0.1},
                         {6, 7, 0.01}, {7, 8, 0.01}, {5, 6, 5.0}};
  const auto fine = hdbscanFromMst(9, e, HdbscanParams{3, -1, false, 0.0});
  EXPECT_EQ(renumberByFirstIndex(fine.labels), (std::vector<std::uint32_t>{1, 1, 1, 2, 2, 2, 3, 3, 3}));
  const auto coarse = hdbscanFromMst(9, e, HdbscanParams{3, -1, false, 0.5});
  EXPECT_EQ(renumberByFirstIndex(coarse.labels), (std::vector<std::uint32_t>{1, 1, 1, 1, 1, 1, 2, 2, 2}));
}
