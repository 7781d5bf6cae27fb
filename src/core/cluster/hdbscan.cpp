#include "pcl_smac/core/cluster/hdbscan.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include <pcl/search/kdtree.h>

#include "pcl_smac/core/error.h"

namespace pcl_smac {
namespace {

constexpr double kMinDistance = 1e-12;

// A strict total order on edges (weight, then the smaller and the larger end), so that the
// minimum spanning tree is unique and ties between equal weights (frequent: a point's
// mutual reachability to all its close neighbours is its core distance) are broken the
// same way by every implementation.
bool edgeKeyLess(double wa, std::size_t a0, std::size_t a1, double wb, std::size_t b0, std::size_t b1) {
  if (wa != wb) return wa < wb;
  const std::size_t alo = std::min(a0, a1), blo = std::min(b0, b1);
  if (alo != blo) return alo < blo;
  return std::max(a0, a1) < std::max(b0, b1);
}
bool edgeLess(const MstEdge& x, const MstEdge& y) { return edgeKeyLess(x.weight, x.a, x.b, y.weight, y.a, y.b); }

struct LinkageNode {
  std::size_t left, right;
  double distance;
  std::size_t size;
};

// Single linkage from sorted MST edges (scipy / hdbscan `label` step): node n + i is the
// i-th merge.
std::vector<LinkageNode> singleLinkage(std::size_t n, std::vector<MstEdge>& edges) {
  std::sort(edges.begin(), edges.end(), edgeLess);
  std::vector<std::size_t> parent(2 * n - 1), size(2 * n - 1, 1);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](std::size_t x) {
    std::size_t r = x;
    while (parent[r] != r) r = parent[r];
    while (parent[x] != r) {
      const std::size_t nx = parent[x];
      parent[x] = r;
      x = nx;
    }
    return r;
  };
  std::vector<LinkageNode> nodes;
  nodes.reserve(n - 1);
  std::size_t next = n;
  for (const MstEdge& e : edges) {
    const std::size_t ra = find(e.a), rb = find(e.b);
    if (ra == rb) throw Error("HDBSCAN: the spanning tree has a cycle");
    nodes.push_back({ra, rb, e.weight, size[ra] + size[rb]});
    parent[ra] = parent[rb] = next;
    size[next] = size[ra] + size[rb];
    ++next;
  }
  return nodes;
}

std::vector<CondensedTreeRow> condense(std::size_t n, const std::vector<LinkageNode>& nodes,
                                       std::size_t min_cluster_size) {
  std::vector<CondensedTreeRow> rows;
  if (n < 2) return rows;
  const std::size_t root = 2 * n - 2;
  auto sizeOf = [&](std::size_t v) { return v < n ? std::size_t{1} : nodes[v - n].size; };
  std::vector<std::size_t> relabel(2 * n - 1, 0);
  std::vector<char> ignore(2 * n - 1, 0);
  std::size_t next_label = n + 1;
  relabel[root] = n;
  std::vector<std::size_t> stack;
  auto dropSubtree = [&](std::size_t top, std::size_t cluster, double lambda) {
    stack.assign(1, top);
    while (!stack.empty()) {
      const std::size_t v = stack.back();
      stack.pop_back();
      ignore[v] = 1;
      if (v < n) {
        rows.push_back({cluster, v, lambda, 1});
      } else {
        stack.push_back(nodes[v - n].right);
        stack.push_back(nodes[v - n].left);
      }
    }
  };
  // Breadth-first from the root, as hdbscan's bfs_from_hierarchy.
  std::vector<std::size_t> order{root};
  for (std::size_t q = 0; q < order.size(); ++q)
    if (order[q] >= n) {
      order.push_back(nodes[order[q] - n].left);
      order.push_back(nodes[order[q] - n].right);
    }
  for (const std::size_t v : order) {
    if (v < n || ignore[v]) continue;
    const LinkageNode& node = nodes[v - n];
    const double lambda = 1.0 / std::max(node.distance, kMinDistance);
    const std::size_t lc = sizeOf(node.left), rc = sizeOf(node.right);
    const std::size_t me = relabel[v];
    if (lc >= min_cluster_size && rc >= min_cluster_size) {
      relabel[node.left] = next_label++;
      rows.push_back({me, relabel[node.left], lambda, lc});
      relabel[node.right] = next_label++;
      rows.push_back({me, relabel[node.right], lambda, rc});
    } else if (lc < min_cluster_size && rc < min_cluster_size) {
      dropSubtree(node.left, me, lambda);
      dropSubtree(node.right, me, lambda);
    } else if (lc < min_cluster_size) {
      relabel[node.right] = me;
      dropSubtree(node.left, me, lambda);
    } else {
      relabel[node.left] = me;
      dropSubtree(node.right, me, lambda);
    }
  }
  return rows;
}

// Excess of mass, as hdbscan's get_clusters(..., 'eom'); returns the selected clusters.
std::vector<char> selectEom(std::size_t n, const std::vector<CondensedTreeRow>& rows, bool allow_single) {
  std::size_t max_label = n;
  for (const auto& r : rows) max_label = std::max(max_label, r.child_size > 1 ? r.child : r.parent);
  const std::size_t clusters = max_label - n + 1;
  std::vector<double> birth(clusters, 0.0), stability(clusters, 0.0);
  for (const auto& r : rows)
    if (r.child_size > 1) birth[r.child - n] = r.lambda;
  birth[0] = 0.0;
  for (const auto& r : rows) stability[r.parent - n] += (r.lambda - birth[r.parent - n]) * static_cast<double>(r.child_size);
  std::vector<std::vector<std::size_t>> children(clusters);
  for (const auto& r : rows)
    if (r.child_size > 1) children[r.parent - n].push_back(r.child - n);
  std::vector<char> selected(clusters, 1);
  if (!allow_single) selected[0] = 0;
  // Children have larger labels than their parents: walk from the largest label down.
  std::vector<std::size_t> stack;
  for (std::size_t c = clusters; c-- > (allow_single ? 0 : 1);) {
    double subtree = 0.0;
    for (const std::size_t ch : children[c]) subtree += stability[ch];
    if (subtree > stability[c]) {
      selected[c] = 0;
      stability[c] = subtree;
    } else {
      stack.assign(children[c].begin(), children[c].end());
      while (!stack.empty()) {
        const std::size_t d = stack.back();
        stack.pop_back();
        selected[d] = 0;
        stack.insert(stack.end(), children[d].begin(), children[d].end());
      }
    }
  }
  return selected;
}

}  // namespace

HdbscanResult hdbscanFromMst(std::size_t n, std::vector<MstEdge> edges, const HdbscanParams& params) {
  if (params.min_cluster_size < 2) throw Error("HDBSCAN: min_cluster_size must be at least 2");
  HdbscanResult result;
  result.labels.assign(n, -1);
  if (n < 2 || n < static_cast<std::size_t>(params.min_cluster_size)) return result;
  if (edges.size() != n - 1) throw Error("HDBSCAN: a spanning tree of n points has n - 1 edges");
  const std::vector<LinkageNode> nodes = singleLinkage(n, edges);
  result.condensed_tree = condense(n, nodes, static_cast<std::size_t>(params.min_cluster_size));
  std::vector<char> selected = selectEom(n, result.condensed_tree, params.allow_single_cluster);

  // Every point takes the nearest selected ancestor in the condensed tree (do_labelling).
  const std::size_t clusters = selected.size();
  std::vector<std::size_t> cluster_parent(clusters, 0);
  std::vector<std::size_t> point_parent(n, 0);
  std::vector<double> point_lambda(n, 0.0);
  double root_child_max_lambda = 0.0;
  for (const auto& r : result.condensed_tree) {
    if (r.child_size > 1) cluster_parent[r.child - n] = r.parent - n;
    else {
      point_parent[r.child] = r.parent - n;
      point_lambda[r.child] = r.lambda;
    }
    if (r.parent == n) root_child_max_lambda = std::max(root_child_max_lambda, r.lambda);
  }
  if (params.cluster_selection_epsilon > 0.0) {
    // epsilon_search / traverse_upwards of hdbscan: births below epsilon climb up.
    std::vector<double> birth(clusters, 0.0);
    for (const auto& r : result.condensed_tree)
      if (r.child_size > 1) birth[r.child - n] = r.lambda;
    std::vector<std::vector<std::size_t>> children(clusters);
    for (std::size_t c = 1; c < clusters; ++c) children[cluster_parent[c]].push_back(c);
    std::vector<char> chosen(clusters, 0), processed(clusters, 0);
    for (std::size_t c = 1; c < clusters; ++c) {
      if (!selected[c]) continue;
      if (1.0 / birth[c] >= params.cluster_selection_epsilon) {
        chosen[c] = 1;
        continue;
      }
      if (processed[c]) continue;
      std::size_t up = c;
      while (true) {
        const std::size_t parent = cluster_parent[up];
        if (parent == 0) {
          if (params.allow_single_cluster) up = 0;
          break;
        }
        up = parent;
        if (1.0 / birth[up] > params.cluster_selection_epsilon) break;
      }
      chosen[up] = 1;
      std::vector<std::size_t> stack(children[up]);
      while (!stack.empty()) {
        const std::size_t d = stack.back();
        stack.pop_back();
        processed[d] = 1;
        stack.insert(stack.end(), children[d].begin(), children[d].end());
      }
    }
    // A cluster chosen inside another chosen one is dropped (the outer one holds it).
    for (std::size_t c = 0; c < clusters; ++c) {
      if (!chosen[c]) continue;
      for (std::size_t a = c; a != 0;) {
        a = cluster_parent[a];
        if (chosen[a] && a != c) {
          chosen[c] = 0;
          break;
        }
      }
    }
    selected.assign(chosen.begin(), chosen.end());
  }
  std::vector<int> label_of(clusters, -1);
  int next = 0;
  for (std::size_t c = 0; c < clusters; ++c)
    if (selected[c]) label_of[c] = next++;
  const bool single = params.allow_single_cluster && next == 1 && selected[0];
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t c = point_parent[i];
    while (c != 0 && !selected[c]) c = cluster_parent[c];
    if (c != 0) result.labels[i] = label_of[c];
    else if (single && point_lambda[i] >= root_child_max_lambda) result.labels[i] = label_of[0];
  }
  return result;
}

HdbscanResult hdbscan(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, const HdbscanParams& params) {
  if (!cloud) throw Error("HDBSCAN: no input cloud");
  if (params.min_cluster_size < 2) throw Error("HDBSCAN: min_cluster_size must be at least 2");
  const int min_samples = params.min_samples > 0 ? params.min_samples : params.min_cluster_size;
  const std::size_t n = cloud->size();
  std::vector<double> core(n, 0.0);
  if (n >= 2) {
    pcl::search::KdTree<pcl::PointXYZ> tree;
    tree.setSortedResults(true);
    tree.setInputCloud(cloud);
    const int k = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(min_samples) + 1, n));
    std::vector<int> idx;
    std::vector<float> d2;
    for (std::size_t i = 0; i < n; ++i) {
      tree.nearestKSearch((*cloud)[i], k, idx, d2);
      // The query point is among its own neighbours (distance 0): the min_samples-th
      // neighbour not counting it is the last of k = min_samples + 1 results.
      // Recomputed in double from the coordinates, so that core distances and the pair
      // distances of the spanning tree compare exactly.
      double worst = 0.0;
      for (const int j : idx) {
        const double dx = static_cast<double>((*cloud)[j].x) - (*cloud)[i].x;
        const double dy = static_cast<double>((*cloud)[j].y) - (*cloud)[i].y;
        const double dz = static_cast<double>((*cloud)[j].z) - (*cloud)[i].z;
        worst = std::max(worst, dx * dx + dy * dy + dz * dz);
      }
      core[i] = std::sqrt(worst);
    }
  }
  // Prim's algorithm on the dense mutual-reachability graph.
  std::vector<MstEdge> edges;
  if (n >= 2) {
    edges.reserve(n - 1);
    std::vector<double> best(n, std::numeric_limits<double>::infinity());
    std::vector<std::size_t> from(n, 0);
    std::vector<char> in_tree(n, 0);
    std::vector<float> xs(n), ys(n), zs(n);
    for (std::size_t i = 0; i < n; ++i) {
      xs[i] = (*cloud)[i].x;
      ys[i] = (*cloud)[i].y;
      zs[i] = (*cloud)[i].z;
    }
    std::size_t current = 0;
    in_tree[0] = 1;
    for (std::size_t step = 1; step < n; ++step) {
      const double cc = core[current];
      const float cx = xs[current], cy = ys[current], cz = zs[current];
      std::size_t arg = n;
      double arg_best = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < n; ++j) {
        if (in_tree[j]) continue;
        const double dx = static_cast<double>(xs[j]) - cx, dy = static_cast<double>(ys[j]) - cy,
                     dz = static_cast<double>(zs[j]) - cz;
        const double d = std::max({std::sqrt(dx * dx + dy * dy + dz * dz), cc, core[j]});
        if (edgeKeyLess(d, current, j, best[j], from[j], j)) {
          best[j] = d;
          from[j] = current;
        }
        if (arg == n || edgeKeyLess(best[j], from[j], j, arg_best, from[arg], arg)) {
          arg_best = best[j];
          arg = j;
        }
      }
      in_tree[arg] = 1;
      edges.push_back({from[arg], arg, best[arg]});
      current = arg;
    }
  }
  HdbscanResult result = hdbscanFromMst(n, std::move(edges), params);
  result.core_distances = std::move(core);
  return result;
}

}  // namespace pcl_smac
