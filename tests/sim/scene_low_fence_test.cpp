// Low railings: a share of the fences are railings below about 1.1 m instead of panels up to
// 2 m, drawn from their own stream, so the share changes the fences and nothing else.
#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

#include "pcl_smac/sim/scene.h"
#include "support/mesh_triangles.h"
#include "test_support.h"

namespace pcl_smac::sim {
namespace {

constexpr float kFence = 51.0f;

std::vector<pcl_smac_test::TriangleKey> withoutFences(const TriangleMesh& m) {
  std::vector<pcl_smac_test::TriangleKey> out;
  for (const auto& k : pcl_smac_test::sortedTriangles(m))
    if (k[9] != kFence) out.push_back(k);
  return out;
}

// The vertical extent of each fence triangle: a panel's sides span its height, a post's its
// length (both start 0.1 m below the ground).
std::vector<float> fenceTops(const TriangleMesh& m) {
  std::vector<float> tops;
  for (const auto& k : pcl_smac_test::sortedTriangles(m)) {
    if (k[9] != kFence) continue;
    const float lo = std::min({k[2], k[5], k[8]}), hi = std::max({k[2], k[5], k[8]});
    tops.push_back(hi - lo);
  }
  return tops;
}

float quantile(std::vector<float> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

TEST(SceneLowFences, RailingsReplaceTallPanelsAndNothingElse) {
  SceneParams panels, railings, share;
  panels.low_fence_share = 0.0;
  railings.low_fence_share = 1.0;
  std::vector<float> panel_tops, railing_tops;
  std::size_t panel_fences = 0, railing_fences = 0, share_fences = 0;
  for (std::uint64_t seed = 1; seed <= 24; ++seed) {
    const Scene a = generateScene(panels, seed), b = generateScene(railings, seed), c = generateScene(share, seed);
    EXPECT_EQ(a.thing_count, b.thing_count) << seed;
    EXPECT_EQ(withoutFences(a.static_mesh), withoutFences(b.static_mesh)) << seed;
    EXPECT_EQ(withoutFences(a.static_mesh), withoutFences(c.static_mesh)) << seed;
    const auto ta = fenceTops(a.static_mesh), tb = fenceTops(b.static_mesh), tc = fenceTops(c.static_mesh);
    panel_tops.insert(panel_tops.end(), ta.begin(), ta.end());
    railing_tops.insert(railing_tops.end(), tb.begin(), tb.end());
    panel_fences += ta.size();
    railing_fences += tb.size();
    share_fences += tc.size();
  }
  ASSERT_GT(panel_tops.size(), 100u);
  ASSERT_GT(railing_tops.size(), 100u);
  // Panels reach 0.9-2 m (plus the 0.1 m they are sunk); no railing triangle spans more than
  // 1.1 m + 0.03 m of post + 0.1 m sunk.
  EXPECT_GT(*std::max_element(panel_tops.begin(), panel_tops.end()), 1.5f);
  EXPECT_LE(*std::max_element(railing_tops.begin(), railing_tops.end()), 1.24f);
  EXPECT_LT(quantile(railing_tops, 0.9), quantile(panel_tops, 0.9));
  // Railings are bars: many more triangles than the panels; the default mixes both.
  EXPECT_GT(railing_fences, panel_fences);
  EXPECT_GT(share_fences, panel_fences);
  EXPECT_LT(share_fences, railing_fences);
}

TEST(SceneLowFences, ShareOutsideZeroToOneIsRefused) {
  SceneParams p;
  p.low_fence_share = -0.1;
  EXPECT_NE(pcl_smac_test::errorOf([&] { generateScene(p, 1); }).find("low_fence_share"), std::string::npos);
}

}  // namespace
}  // namespace pcl_smac::sim
