// The figure of a labelled scan: the key lists exactly the classes present with their
// counts, its swatches carry the class colours, the views and the ground-truth comparison.
#include <gtest/gtest.h>

#include <algorithm>

#include "pcl_smac/core/panoptic_figure.h"
#include "pcl_smac/core/range_projection.h"
#include "pcl_smac/core/sensor.h"
#include "test_support.h"

using namespace pcl_smac;

namespace {

// A small scene: road all around, vegetation on the left, two cars ahead.
struct Scene {
  Cloud cloud;
  std::vector<std::uint32_t> labels;
};

Scene scene() {
  Scene s;
  auto add = [&](double r, double az, double el, std::uint32_t label) {
    s.cloud.push_back(pcl_smac_test::polarPoint(r, az, el));
    s.labels.push_back(label);
  };
  for (int a = 0; a < 720; ++a) add(12.0, a * 0.5 - 180, -8.0, 40);            // road
  for (int a = 0; a < 100; ++a) add(20.0, 60 + a * 0.2, -2.0, 70);            // vegetation
  for (int a = 0; a < 40; ++a) add(15.0, -5 + a * 0.1, -3.0, encodePanoptic(10, 1));  // car 1
  for (int a = 0; a < 30; ++a) add(25.0, 10 + a * 0.1, -2.5, encodePanoptic(10, 2));  // car 2
  s.cloud.width = static_cast<std::uint32_t>(s.cloud.size());
  s.cloud.height = 1;
  return s;
}

bool hasPixel(const RgbImage& img, const PixelBox& b, Rgb c) {
  for (int y = b.y0; y < b.y1; ++y)
    for (int x = b.x0; x < b.x1; ++x) {
      const std::uint8_t* p = &img.rgb[(static_cast<std::size_t>(y) * img.width + x) * 3];
      if (p[0] == c[0] && p[1] == c[1] && p[2] == c[2]) return true;
    }
  return false;
}

}  // namespace

TEST(ClassKey, ListsExactlyTheClassesPresentWithTheirCounts) {
  const ClassConfig classes = ClassConfig::loadDefault();
  const Scene s = scene();
  const std::vector<ClassKeyEntry> key = classKey(s.labels, classes);
  ASSERT_EQ(key.size(), 3u);
  EXPECT_EQ(key[0].name, "car");
  EXPECT_EQ(key[0].points, 70u);
  EXPECT_EQ(key[0].instances, 2u);
  EXPECT_EQ(key[1].name, "road");
  EXPECT_EQ(key[1].points, 720u);
  EXPECT_EQ(key[2].name, "vegetation");
  EXPECT_EQ(key[2].points, 100u);
  EXPECT_EQ(key[2].colour, classes.rawColor(70));
  const std::string csv = classKeyCsv(key);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "raw_id,class,r,g,b,points,instances,truth_points");
  EXPECT_NE(csv.find("\n10,car,"), std::string::npos);
  EXPECT_THROW(classKey(s.labels, classes, {1, 2}), Error);
}

TEST(PanopticFigure, KeySwatchesCarryTheClassColours) {
  const ClassConfig classes = ClassConfig::loadDefault();
  const Scene s = scene();
  const RangeImage image = RangeProjection(SensorParams::hdl64()).project(s.cloud);
  PanopticFigureOptions o;
  o.title = "scene.pcd";
  o.subtitle = "test";
  o.instance_outlines = true;
  const PanopticFigure fig = renderPanopticFigure(s.cloud, s.labels, image, classes, o);
  ASSERT_EQ(fig.views.size(), 1u);
  EXPECT_EQ(fig.views[0].x1 - fig.views[0].x0, 800);
  EXPECT_GE(fig.image.width, fig.key.x1);
  EXPECT_GE(fig.image.width, 2048);  // the range view, one pixel per column
  for (const ClassKeyEntry& e : fig.entries) EXPECT_TRUE(hasPixel(fig.image, fig.key, e.colour)) << e.name;
  EXPECT_FALSE(hasPixel(fig.image, fig.key, classes.rawColor(50))) << "building is not in the scene";
  // The sensor origin is marked in white at the centre of the top view.
  const PixelBox& v = fig.views[0];
  EXPECT_TRUE(hasPixel(fig.image, {(v.x0 + v.x1) / 2 - 2, (v.y0 + v.y1) / 2 - 2, (v.x0 + v.x1) / 2 + 3, (v.y0 + v.y1) / 2 + 3},
                       {255, 255, 255}));
  // The title band has text.
  EXPECT_FALSE(hasPixel(fig.image, {0, 0, 20, 20}, {0, 0, 0}));
  std::size_t ink = 0;
  for (int y = 5; y < 40; ++y)
    for (int x = 20; x < 200; ++x) ink += fig.image.rgb[(static_cast<std::size_t>(y) * fig.image.width + x) * 3] < 128;
  EXPECT_GT(ink, 30u);
}

TEST(PanopticFigure, ComparesWithTheTruthAndCountsTheWrongPoints) {
  const ClassConfig classes = ClassConfig::loadDefault();
  const Scene s = scene();
  std::vector<std::uint32_t> truth = s.labels;
  for (std::size_t i = 720; i < 720 + 25; ++i) truth[i] = 50;  // 25 vegetation points are building
  const RangeImage image = RangeProjection(SensorParams::hdl64()).project(s.cloud);
  const PanopticFigure fig = renderPanopticFigure(s.cloud, s.labels, image, classes, {}, truth);
  EXPECT_EQ(fig.views.size(), 3u);
  EXPECT_EQ(fig.wrong_points, 25u);
  ASSERT_EQ(fig.entries.size(), 4u);  // building is present in the truth
  EXPECT_EQ(fig.entries[2].name, "building");  // raw ids 10, 40, 50, 70
  EXPECT_EQ(fig.entries[2].points, 0u);
  EXPECT_EQ(fig.entries[2].truth_points, 25u);
  EXPECT_TRUE(hasPixel(fig.image, fig.key, classes.rawColor(50)));
  EXPECT_TRUE(hasPixel(fig.image, fig.views[2], {255, 40, 40}));  // the wrong points, in red
}

TEST(PanopticFigure, RefusesMismatchedSizes) {
  const ClassConfig classes = ClassConfig::loadDefault();
  Scene s = scene();
  const RangeImage image = RangeProjection(SensorParams::hdl64()).project(s.cloud);
  std::vector<std::uint32_t> short_labels(s.labels.begin(), s.labels.end() - 1);
  EXPECT_THROW(renderPanopticFigure(s.cloud, short_labels, image, classes, {}), Error);
}
