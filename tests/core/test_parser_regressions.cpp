// The YAML parsers on the inputs in fuzz/regressions/<target>/: a file named refused_* must be
// refused with exactly pcl_smac::Error naming the file (no yaml-cpp or standard exception may
// escape); any other file must be accepted. The inputs are the complex key that once crashed
// fuzz_panoptic_params and its relatives: sequence, mapping and null keys, keys repeated (also
// through an alias or as the same number written twice), undefined aliases, values of the wrong
// shape, and anchors / aliases used as intended. Accepted parameters must also cluster a small
// scene (under the sanitizer pass: without undefined behaviour; tiny_bfs_radius.yaml, bfs_radius
// 3.01e-30, once overflowed the BFS bucket index).
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "pcl_smac/core/error.h"
#include "pcl_smac/core/cluster/instance_backends.h"
#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/pipeline/panoptic_pipeline.h"
#include "pcl_smac/core/range/sensor.h"
#include "test_support.h"

namespace {

using namespace pcl_smac;
using pcl_smac_test::errorOf;
using pcl_smac_test::checkFuzzRegressions;

}  // namespace

TEST(ParserRegressions, PanopticParamsRefuseBadKeysWithAnErrorNamingTheFile) {
  ForegroundPoints scene;
  for (int i = 0; i < 40; ++i) {
    const float x = (i % 3) * 4.0f + 0.01f * i, y = (i % 2) * 3.0f;
    scene.push(x, y, x, y, 0.0f, 1 + i % 3);
  }
  const ClassConfig classes = ClassConfig::loadDefault();
  const int refused = checkFuzzRegressions("fuzz_panoptic_params", [&](const std::string& path) {
    const PanopticParams p = PanopticParams::load(path);
    EXPECT_EQ(makeInstanceBackend(p.instance, classes)->cluster(scene).size(), scene.size());
  });
  EXPECT_GE(refused, 14);
}

TEST(ParserRegressions, TheComplexKeyNamesTheFileAndTheLine) {
  const std::string msg = errorOf([] { PanopticParams::parse("? backend: hdbscan\n: 0.25\n", "crash.yaml"); });
  EXPECT_EQ(msg, "crash.yaml: a mapping as a key (keys must be plain names) at line 1");
  EXPECT_EQ(errorOf([] { PanopticParams::parse("knn:\n  k: 3\n  k: 5\n", "d.yaml"); }),
            "d.yaml: key 'knn.k' appears twice");
}

TEST(ParserRegressions, ClassConfigsRefuseBadKeysWithAnErrorNamingTheFile) {
  const int refused = checkFuzzRegressions("fuzz_class_config", [](const std::string& path) {
    const ClassConfig c = ClassConfig::load(path);
    EXPECT_EQ(c.numClasses(), 3);
  });
  EXPECT_GE(refused, 11);
}

TEST(ParserRegressions, SensorFilesRefuseBadKeysWithAnErrorNamingTheFile) {
  const int refused = checkFuzzRegressions("fuzz_sensor_yaml", [](const std::string& path) {
    const SensorParams s = SensorParams::load(path);
    EXPECT_EQ(s.height, 16);
    EXPECT_DOUBLE_EQ(s.min_range, 1.5);
    EXPECT_DOUBLE_EQ(s.mount_height, 1.5);
  });
  EXPECT_GE(refused, 8);
}

TEST(ParserRegressions, SensorValueOfTheWrongTypeNamesTheKeyOnce) {
  pcl_smac_test::ScratchDir dir;
  const std::string path = dir.file("s.yaml");
  std::ofstream(path) << "base: hdl64\nwidth: {w: 2048}\n";
  EXPECT_EQ(errorOf([&] { SensorParams::load(path); }), path + ": key 'width' has a value of the wrong type");
}
