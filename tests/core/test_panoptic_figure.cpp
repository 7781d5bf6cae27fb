// The figures that explain themselves. The figure of a labelled scan: the key lists exactly
// the classes present with their counts, its swatches carry the class colours, the views and
// the ground-truth comparison. The range figure: title, captions, axes and keys, in pixels
// and in its text twin.
#include <gtest/gtest.h>

#include <algorithm>

#include "pcl_smac/core/eval/panoptic_figure.h"
#include "pcl_smac/core/eval/range_figure.h"
#include "pcl_smac/core/range/range_projection.h"
#include "pcl_smac/core/range/sensor.h"
#include "test_support.h"

using namespace pcl_smac;

namespace {

// A small scene: road all around, vegetation on the left, two cars ahead.
using Scene = pcl_smac_test::LabelledScan;

Scene scene() {
  Scene s;
  const auto add = [&](double r, double az, double el, std::uint32_t label) { s.add(r, az, el, label); };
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

// Pixels darker than mid-grey in a box: drawn text and lines on the white background.
std::size_t inkIn(const RgbImage& img, const PixelBox& b) {
  std::size_t ink = 0;
  for (int y = b.y0; y < b.y1; ++y)
    for (int x = b.x0; x < b.x1; ++x) ink += img.rgb[(static_cast<std::size_t>(y) * img.width + x) * 3 + 1] < 128;
  return ink;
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

TEST(RangeFigure, DrawsTitleCaptionsAxesAndKeysAndKeepsTheirTexts) {
  const Scene s = scene();
  const RangeImage image = RangeProjection(SensorParams::hdl64()).project(s.cloud);
  const ClassConfig classes = ClassConfig::loadDefault();
  const std::vector<RangeFigurePanel> panels{
      {"depth", colorizeRange(image)}, {"class", colorizeRawLabels(image, pixelRawClasses(image, s.labels), classes)}};
  RangeFigureOptions o;
  o.title = "scene.bin projected on hdl64";
  o.row_scale = 3;
  o.classes = classKey(s.labels, classes);
  const RangeFigure fig = renderRangeFigure(panels, o);
  ASSERT_EQ(fig.panels.size(), 2u);
  for (const PixelBox& b : fig.panels) {
    EXPECT_EQ(b.x1 - b.x0, 2048);
    EXPECT_EQ(b.y1 - b.y0, 64 * 3);
    EXPECT_LE(b.x1, fig.image.width);
    EXPECT_LE(b.y1, fig.image.height);
  }
  EXPECT_GE(fig.panels[1].y0, fig.panels[0].y1);
  // Text in the title band, in both keys; the class swatches and the depth bar's colours.
  EXPECT_GT(inkIn(fig.image, fig.title), 30u);
  EXPECT_GT(inkIn(fig.image, fig.depth_key), 30u);
  EXPECT_GT(inkIn(fig.image, fig.class_key), 30u);
  for (const ClassKeyEntry& e : o.classes) EXPECT_TRUE(hasPixel(fig.image, fig.class_key, e.colour)) << e.name;
  EXPECT_TRUE(hasPixel(fig.image, fig.depth_key, depthColour(0.0f)));
  EXPECT_TRUE(hasPixel(fig.image, fig.depth_key, depthColour(80.0f)));
  // The text twin: the title, the captions, the axis labels, the keys with the class counts.
  const auto has = [&](const std::string& t) { return std::find(fig.texts.begin(), fig.texts.end(), t) != fig.texts.end(); };
  for (const std::string t : {"scene.bin projected on hdl64", "depth", "class", "row (beam)", "depth [m]", ">= 80", "20",
                              "azimuth [deg] (0 ahead, positive to the left)", "road 720", "vegetation 100", "car 70"})
    EXPECT_TRUE(has(t)) << t;
  EXPECT_FALSE(has("building 0"));
  // Without classes there is no class key.
  o.classes.clear();
  const RangeFigure plain = renderRangeFigure({{"depth", colorizeRange(image)}}, o);
  EXPECT_EQ(plain.class_key.x1, 0);
  EXPECT_FALSE(std::find(plain.texts.begin(), plain.texts.end(), "class") != plain.texts.end());
}

TEST(RangeFigure, RefusesWhatCannotBeDrawn) {
  const Scene s = scene();
  const RangeImage image = RangeProjection(SensorParams::hdl64()).project(s.cloud);
  EXPECT_THROW(pixelRawClasses(image, {1, 2, 3}), Error);  // not one label per point
  RangeFigureOptions o;
  EXPECT_THROW(renderRangeFigure({}, o), Error);
  EXPECT_THROW(renderRangeFigure({{"a", RgbImage(8, 4)}, {"b", RgbImage(9, 4)}}, o), Error);
  EXPECT_THROW(renderRangeFigure({{"a", RgbImage()}}, o), Error);
  o.row_scale = 0;
  EXPECT_THROW(renderRangeFigure({{"a", RgbImage(8, 4)}}, o), Error);
}
