// Charts through PLplot: the pixels (size, ink in the title and legend areas) and the SVG
// twin's text (title, axis labels, series names, log-scale tick values).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "pcl_smac/core/error.h"
#include "pcl_smac/core/eval/plot.h"
#include "pcl_smac/core/io/read_file.h"
#include "test_support.h"

using namespace pcl_smac;

namespace {

PlotFigure sampleFigure() {
  PlotFigure f;
  f.title = "run demo_run";
  PlotPanel loss{"losses", "step", "loss (log scale)", true, NAN, NAN, {}};
  PlotSeries total{"total", {}, {}, {0, 0, 0}, false}, wce{"weighted CE", {}, {}, {214, 39, 40}, false};
  for (int i = 0; i <= 100; ++i) {
    total.x.push_back(i * 10), total.y.push_back(50.0 / (1 + i));
    wce.x.push_back(i * 10), wce.y.push_back(i == 50 ? NAN : 5.0 / (1 + i));
  }
  loss.series = {total, wce};
  PlotPanel val{"validation", "step", "score", false, 0.0, 1.0, {}};
  val.series = {{"PQ", {0, 500, 1000}, {0.1, 0.3, 0.4}, {0, 0, 0}, true}};
  f.panels = {loss, val};
  return f;
}

std::size_t inkIn(const RgbImage& img, int x0, int y0, int x1, int y1) {
  std::size_t n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const std::uint8_t* p = &img.rgb[(static_cast<std::size_t>(y) * img.width + x) * 3];
      n += (p[0] < 200 || p[1] < 200 || p[2] < 200);
    }
  return n;
}

}  // namespace

TEST(Plot, PixelsHaveTitleAxesAndLegend) {
  const PlotFigure f = sampleFigure();
  const RgbImage img = drawPlot(f);
  EXPECT_EQ(img.width, f.width);
  EXPECT_EQ(img.height, 60 + 2 * f.panel_height);
  EXPECT_GT(inkIn(img, f.width / 2 - 100, 10, f.width / 2 + 100, 50), 100u);          // the title
  EXPECT_GT(inkIn(img, f.width - 190, 60, f.width, 60 + f.panel_height / 2), 100u);   // the legend
  EXPECT_GT(inkIn(img, 0, 60, 70, 60 + f.panel_height), 100u);                        // y tick values
  EXPECT_EQ(inkIn(img, 0, 0, 10, 10), 0u);                                            // white background
}

TEST(Plot, SvgKeepsTheTextAsText) {
  const std::vector<std::string> texts = svgTexts(plotSvg(sampleFigure()));
  for (const std::string want : {"run demo_run", "losses", "step", "loss (log scale)", "total", "weighted CE",
                                 "validation", "score", "PQ"})
    EXPECT_NE(std::find(texts.begin(), texts.end(), want), texts.end()) << want;
  // The log axis is labelled in powers of ten: "10" followed by the exponent.
  EXPECT_NE(std::find(texts.begin(), texts.end(), "10-1"), texts.end());
  EXPECT_NE(std::find(texts.begin(), texts.end(), "101"), texts.end());
}

TEST(Plot, SvgTextsDecodesReferences) {
  const std::string svg = "<svg><text x='1'><tspan>&#x50;&#81;&amp;</tspan><tspan>a</tspan></text><text>b</text></svg>";
  EXPECT_EQ(svgTexts(svg), (std::vector<std::string>{"PQ&a", "b"}));
}

TEST(Plot, WritesPngAndSvgAndRefusesAnEmptyFigure) {
  pcl_smac_test::ScratchDir dir;
  writePlot(sampleFigure(), dir.file("c.png"), dir.file("c.svg"));
  EXPECT_GT(std::filesystem::file_size(dir.file("c.png")), 5000u);
  EXPECT_NE(readWholeFile(dir.file("c.svg")).find("</svg>"), std::string::npos);
  EXPECT_EQ(dir.entryCount(), 2u);  // no temporaries left
  PlotFigure empty;
  EXPECT_THROW(writePlot(empty, dir.file("e.png"), ""), Error);
  EXPECT_FALSE(std::filesystem::exists(dir.file("e.png")));
}

TEST(ImageCanvas, DrawsOverThePixels) {
  RgbImage img(200, 100);
  std::fill(img.rgb.begin(), img.rgb.end(), std::uint8_t{255});
  {
    ImageCanvas canvas(img);
    canvas.fill(10, 10, 30, 30, {10, 200, 10});
    canvas.text(100, 60, "key", 14, {0, 0, 0}, 0.5);
  }
  const std::uint8_t* p = &img.rgb[(20 * 200 + 20) * 3];
  EXPECT_EQ(p[0], 10);
  EXPECT_EQ(p[1], 200);
  EXPECT_EQ(p[2], 10);
  EXPECT_GT(inkIn(img, 80, 45, 120, 70), 20u);
  EXPECT_EQ(inkIn(img, 150, 0, 200, 40), 0u);
}
