// Scene files: the simulator's scene knobs read from and written to YAML, and the errors
// that name the file and the key.
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "pcl_smac/sim/scene.h"
#include "pcl_smac/sim/simulator.h"
#include "test_support.h"

namespace pcl_smac::sim {
namespace {

using pcl_smac_test::expectErrorContaining;
using pcl_smac_test::ScratchDir;

std::string writeText(const ScratchDir& dir, const std::string& name, const std::string& text) {
  const std::string path = dir.file(name);
  std::ofstream(path) << text;
  return path;
}

TEST(SceneFile, KnobsNotNamedKeepTheirDefaults) {
  ScratchDir dir;
  const SceneParams p =
      SceneParams::load(writeText(dir, "two.yaml", "# two knobs\nfoliage_remission_speckle: 0.2\nbackdrop: false\n"));
  const SceneParams defaults;
  EXPECT_DOUBLE_EQ(p.foliage_remission_speckle, 0.2);
  EXPECT_FALSE(p.backdrop);
  EXPECT_DOUBLE_EQ(p.grass_remission_speckle, defaults.grass_remission_speckle);
  EXPECT_DOUBLE_EQ(p.vegetation, defaults.vegetation);
  EXPECT_EQ(p.facade_relief, defaults.facade_relief);
  // A file of comments alone is the defaults.
  const SceneParams c = SceneParams::load(writeText(dir, "comments.yaml", "# nothing set\n"));
  EXPECT_DOUBLE_EQ(c.foliage_remission_speckle, defaults.foliage_remission_speckle);
  EXPECT_TRUE(c.backdrop);
}

TEST(SceneFile, WrittenKnobsReadBackToTheSameValues) {
  ScratchDir dir;
  SceneParams p;
  p.thing_density = 0.37;
  p.vegetation = 1.0 / 3.0;
  p.fence_remission_speckle = 0.123456789012;
  p.person_remission_speckle = 0.0;
  p.remission_speckle_scale = 1.7;
  p.facade_relief = false;
  const std::string path = dir.file("scene.yaml");
  writeSceneFile(path, p, {"a header line"});
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str().rfind("# a header line\n", 0), 0u) << text.str();
  const SceneParams q = SceneParams::load(path);
  EXPECT_EQ(q.thing_density, p.thing_density);
  EXPECT_EQ(q.vegetation, p.vegetation);
  EXPECT_EQ(q.fence_remission_speckle, p.fence_remission_speckle);
  EXPECT_EQ(q.person_remission_speckle, p.person_remission_speckle);
  EXPECT_EQ(q.remission_speckle_scale, p.remission_speckle_scale);
  EXPECT_EQ(q.facade_relief, false);
  EXPECT_EQ(q.backdrop, true);
  // The simulator draws the same scan from the knobs read back.
  SimulatorParams a, b;
  a.scene = p;
  b.scene = q;
  const SimulatedScan sa = Simulator(a).scan(3), sb = Simulator(b).scan(3);
  ASSERT_EQ(sa.cloud.size(), sb.cloud.size());
  EXPECT_EQ(sa.labels, sb.labels);
}

TEST(SceneFile, AKnobChangesTheScans) {
  ScratchDir dir;
  SimulatorParams base, empty;
  empty.scene = SceneParams::load(writeText(dir, "empty.yaml", "thing_density: 0\n"));
  const SimulatedScan a = Simulator(base).scan(4), b = Simulator(empty).scan(4);
  auto things = [](const SimulatedScan& s) {
    std::size_t n = 0;
    for (const std::uint32_t l : s.labels) n += (l >> 16) != 0;
    return n;
  };
  EXPECT_GT(things(a), 1000u);
  EXPECT_EQ(things(b), 0u);
}

TEST(SceneFile, BadFilesAreRefusedNamingTheFileAndTheKey) {
  ScratchDir dir;
  const std::string typo = writeText(dir, "typo.yaml", "foliage_remision_speckle: 0.2\n");
  expectErrorContaining([&] { SceneParams::load(typo); }, typo, "unknown scene knob 'foliage_remision_speckle'");
  const std::string range = writeText(dir, "range.yaml", "crowdedness: 1.5\n");
  expectErrorContaining([&] { SceneParams::load(range); }, range, "crowdedness must be in [0, 1]");
  // Knobs with one bound (negative: the road's) still refuse infinity, which no file could
  // hold: written back it would read "-inf", which YAML does not parse as a number.
  const std::string inf = writeText(dir, "inf.yaml", "sidewalk_remission_speckle: -.inf\n");
  expectErrorContaining([&] { SceneParams::load(inf); }, inf, "sidewalk_remission_speckle must be a finite number");
  const std::string parking_inf = writeText(dir, "parking_inf.yaml", "parking_remission_speckle: -.Inf\n");
  expectErrorContaining([&] { SceneParams::load(parking_inf); }, parking_inf, "parking_remission_speckle must be a finite");
  const std::string type = writeText(dir, "type.yaml", "extent: far\n");
  expectErrorContaining([&] { SceneParams::load(type); }, type, "key 'extent' has a value of the wrong type");
  const std::string list = writeText(dir, "list.yaml", "- 1\n- 2\n");
  expectErrorContaining([&] { SceneParams::load(list); }, list, "not a YAML mapping");
  const std::string twice = writeText(dir, "twice.yaml", "vegetation: 0.1\nvegetation: 0.2\n");
  expectErrorContaining([&] { SceneParams::load(twice); }, twice, "vegetation");
  const std::string missing = dir.file("missing.yaml");
  expectErrorContaining([&] { SceneParams::load(missing); }, missing, "scene file");
}

// The inputs that once crashed fuzz_scene_yaml (fuzz/regressions/fuzz_scene_yaml/, named
// refused_*): each is refused with exactly pcl_smac::Error naming the file.
TEST(SceneFile, EveryFuzzerRegressionIsRefusedNamingTheFile) {
  EXPECT_GE(pcl_smac_test::checkFuzzRegressions("fuzz_scene_yaml", [](const std::string& path) { SceneParams::load(path); }),
            2);
}

}  // namespace
}  // namespace pcl_smac::sim
