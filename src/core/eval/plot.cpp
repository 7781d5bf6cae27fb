#include "pcl_smac/core/eval/plot.h"

#include <plplot.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <string>

#include "pcl_smac/core/io/atomic_file.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/read_file.h"

namespace pcl_smac {
namespace {

std::mutex& plplotLock() {
  static std::mutex m;
  return m;
}

// PLplot reads '#' as the start of an escape sequence.
std::string escaped(const std::string& s) {
  std::string out;
  for (const char c : s) {
    out += c;
    if (c == '#') out += '#';
  }
  return out;
}

// cmap0: 0 background (white), 1 text and axes (black), 2 grid (light grey), 3.. series.
constexpr int kBackground = 0, kInk = 1, kGrid = 2, kFirstSeries = 3;

void setColour(int index, Rgb c) { plscol0(index, c[0], c[1], c[2]); }

// Character height in mm for a capital letter `px` pixels high on a device of `dpi`.
double charMm(double px, double dpi) { return px * 25.4 / dpi / 0.75; }

double devicePixelsPerInch() {
  PLFLT xp = 0, yp = 0;
  PLINT xl = 0, yl = 0, xo = 0, yo = 0;
  plgpage(&xp, &yp, &xl, &yl, &xo, &yo);
  return xp > 1 ? xp : 90.0;
}

bool usable(double y, bool log_y) { return std::isfinite(y) && (!log_y || y > 0); }

struct Range {
  double lo = INFINITY, hi = -INFINITY;
  void add(double v) { lo = std::min(lo, v), hi = std::max(hi, v); }
  bool empty() const { return !(lo <= hi); }
};

// The panel's axis ranges (log10 of the data on a log axis, whole decades).
void panelRanges(const PlotPanel& p, Range& x, Range& y) {
  for (const PlotSeries& s : p.series)
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
      if (std::isfinite(s.x[i]) && usable(s.y[i], p.log_y)) x.add(s.x[i]), y.add(p.log_y ? std::log10(s.y[i]) : s.y[i]);
  if (x.empty()) x.lo = 0, x.hi = 1;
  if (x.hi == x.lo) x.lo -= 1, x.hi += 1;
  if (p.log_y) {
    if (y.empty()) y.lo = 0, y.hi = 1;
    y.lo = std::floor(y.lo), y.hi = std::ceil(y.hi);
    if (y.hi == y.lo) y.hi += 1;
  } else {
    if (std::isfinite(p.y_min)) y.lo = p.y_min;
    if (std::isfinite(p.y_max)) y.hi = p.y_max;
    if (y.empty()) y.lo = 0, y.hi = 1;
    if (y.hi == y.lo) y.lo -= 0.5, y.hi += 0.5;
    if (!std::isfinite(p.y_min) || !std::isfinite(p.y_max)) {
      const double pad = 0.05 * (y.hi - y.lo);
      if (!std::isfinite(p.y_min)) y.lo -= pad;
      if (!std::isfinite(p.y_max)) y.hi += pad;
    }
  }
}

int figureHeight(const PlotFigure& f) { return 60 + f.panel_height * static_cast<int>(f.panels.size()); }

// Draws the figure on the current PLplot stream (already initialised, page begun).
void drawFigure(const PlotFigure& f, double dpi) {
  const double W = f.width, H = figureHeight(f);
  std::size_t n_series = 0;
  for (const PlotPanel& p : f.panels) n_series = std::max(n_series, p.series.size());
  plscmap0n(static_cast<int>(kFirstSeries + n_series));
  setColour(kBackground, {255, 255, 255});
  setColour(kInk, {0, 0, 0});
  setColour(kGrid, {200, 200, 200});
  plvpor(0, 1, 0, 1);
  plwind(0, W, H, 0);
  plcol0(kInk);
  plschr(charMm(16, dpi), 1.0);
  plptex(W / 2, 34, 1, 0, 0.5, escaped(f.title).c_str());
  // One step axis for every panel, so that the panels line up.
  Range shared_x;
  for (const PlotPanel& p : f.panels) {
    Range x, y;
    panelRanges(p, x, y);
    shared_x.add(x.lo), shared_x.add(x.hi);
  }
  for (std::size_t k = 0; k < f.panels.size(); ++k) {
    const PlotPanel& p = f.panels[k];
    const double top = 60 + f.panel_height * static_cast<double>(k) + 36, bottom = top + f.panel_height - 36 - 56;
    plvpor(80 / W, 1 - 200 / W, 1 - bottom / H, 1 - top / H);
    Range x = shared_x, y;
    panelRanges(p, x, y);
    plwind(shared_x.lo, shared_x.hi, y.lo, y.hi);
    plschr(charMm(11, dpi), 1.0);
    const std::string ybox = p.log_y ? "bcnstlv" : "bcnstv";
    plcol0(kGrid);
    plbox("g", 0, 0, p.log_y ? "gl" : "g", 0, 0);
    plcol0(kInk);
    plbox("bcnst", 0, 0, ybox.c_str(), 0, 0);
    plmtex("b", 3.2, 0.5, 0.5, escaped(p.x_label).c_str());
    plmtex("l", 4.2, 0.5, 0.5, escaped(p.y_label).c_str());
    plschr(charMm(13, dpi), 1.0);
    plmtex("t", 1.2, 0.5, 0.5, escaped(p.title).c_str());
    std::vector<PLINT> opts, text_colours, line_colours, line_styles, symbol_colours, symbol_numbers;
    std::vector<PLFLT> line_widths, symbol_scales;
    std::vector<std::string> names;
    std::vector<const char*> name_ptrs, symbols;
    for (std::size_t s = 0; s < p.series.size(); ++s) {
      const PlotSeries& ser = p.series[s];
      const int colour = kFirstSeries + static_cast<int>(s);
      setColour(colour, ser.colour);
      plcol0(colour);
      plwidth(2.0);
      std::vector<PLFLT> xs, ys;
      auto flush = [&]() {
        if (xs.size() > 1) plline(static_cast<PLINT>(xs.size()), xs.data(), ys.data());
        if (ser.markers && !xs.empty()) plstring(static_cast<PLINT>(xs.size()), xs.data(), ys.data(), "#(728)");
        xs.clear(), ys.clear();
      };
      for (std::size_t i = 0; i < ser.x.size() && i < ser.y.size(); ++i) {
        if (!std::isfinite(ser.x[i]) || !usable(ser.y[i], p.log_y)) {
          flush();
          continue;
        }
        xs.push_back(ser.x[i]);
        ys.push_back(p.log_y ? std::log10(ser.y[i]) : ser.y[i]);
      }
      flush();
      plwidth(1.0);
      opts.push_back(PL_LEGEND_LINE | (ser.markers ? PL_LEGEND_SYMBOL : 0));
      text_colours.push_back(kInk);
      line_colours.push_back(colour);
      line_styles.push_back(1);
      line_widths.push_back(2.0);
      symbol_colours.push_back(colour);
      symbol_scales.push_back(1.0);
      symbol_numbers.push_back(ser.markers ? 1 : 0);
      symbols.push_back("#(728)");
      names.push_back(escaped(ser.name));
    }
    for (const std::string& n : names) name_ptrs.push_back(n.c_str());
    if (!names.empty()) {
      PLFLT lw = 0, lh = 0;
      plschr(charMm(11, dpi), 1.0);
      pllegend(&lw, &lh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, PL_POSITION_OUTSIDE | PL_POSITION_RIGHT,
               0.02, 0.0, 0.05, kBackground, kInk, 1, static_cast<PLINT>(names.size()), 1,
               static_cast<PLINT>(names.size()), opts.data(), 1.0, 1.0, 2.0, 0.0, text_colours.data(),
               name_ptrs.data(), nullptr, nullptr, nullptr, nullptr, line_colours.data(), line_styles.data(),
               line_widths.data(), symbol_colours.data(), symbol_scales.data(), symbol_numbers.data(), symbols.data());
    }
  }
}

// PLplot reads its driver table through a temporary file; when that file cannot be written
// (a full disk, a file-size limit) a device is missing and plinit() would end the process.
// Refuse with an error instead.
void requireDevice(const char* name) {
  const int kMaxDevices = 64;
  const char* menus[kMaxDevices];
  const char* names[kMaxDevices];
  const char** menu_list = menus;
  const char** name_list = names;
  int n = kMaxDevices;
  plgDevs(&menu_list, &name_list, &n);
  for (int i = 0; i < n; ++i)
    if (names[i] && std::string(names[i]) == name) return;
  throw Error(std::string("cannot draw: PLplot's '") + name +
              "' device is unavailable (its driver table is read through a temporary file: disk full or a "
              "file-size limit?)");
}

void checkFigure(const PlotFigure& f) {
  if (f.panels.empty()) throw Error("plot '" + f.title + "': no panels");
  if (f.width < 400 || f.panel_height < 150) throw Error("plot '" + f.title + "': figure too small");
}

}  // namespace

RgbImage drawPlot(const PlotFigure& figure) {
  checkFigure(figure);
  RgbImage img(figure.width, figureHeight(figure));
  std::fill(img.rgb.begin(), img.rgb.end(), std::uint8_t{255});
  const std::lock_guard<std::mutex> lock(plplotLock());
  requireDevice("memcairo");
  plsdev("memcairo");
  plsmem(img.width, img.height, img.rgb.data());
  plinit();
  pladv(0);
  drawFigure(figure, devicePixelsPerInch());
  plend();
  return img;
}

std::string plotSvg(const PlotFigure& figure) {
  checkFigure(figure);
  std::string path = (std::filesystem::temp_directory_path() / "pcl_smac_plot_XXXXXX").string();
  const int fd = mkstemp(path.data());
  if (fd < 0) throw fileError(path, "cannot create a temporary file");
  close(fd);
  {
    const std::lock_guard<std::mutex> lock(plplotLock());
    requireDevice("svg");
    plsdev("svg");
    plsfnam(path.c_str());
    const std::string geometry = std::to_string(figure.width) + "x" + std::to_string(figureHeight(figure));
    plsetopt("geometry", geometry.c_str());
    plinit();
    pladv(0);
    drawFigure(figure, devicePixelsPerInch());
    plend();
  }
  std::string text;
  try {
    text = readWholeFile(path, "SVG");
  } catch (...) {
    std::filesystem::remove(path);
    throw;
  }
  std::filesystem::remove(path);
  if (text.find("</svg>") == std::string::npos) throw Error("plot '" + figure.title + "': the SVG device wrote no document");
  return text;
}

void writePlot(const PlotFigure& figure, const std::string& png_path, const std::string& svg_path) {
  writePng(png_path, drawPlot(figure));
  if (!svg_path.empty()) {
    const std::string svg = plotSvg(figure);
    writeFileAtomic(svg_path, svg.data(), svg.size());
  }
}

std::vector<std::string> svgTexts(const std::string& svg) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while ((pos = svg.find("<text", pos)) != std::string::npos) {
    const std::size_t end = svg.find("</text>", pos);
    if (end == std::string::npos) break;
    std::string text;
    bool in_tag = false;
    for (std::size_t i = svg.find('>', pos) + 1; i < end; ++i) {
      const char c = svg[i];
      if (c == '<') in_tag = true;
      else if (c == '>') in_tag = false;
      else if (!in_tag && c == '&') {
        const std::size_t semi = svg.find(';', i);
        const std::string ref = svg.substr(i + 1, semi - i - 1);
        long code = -1;
        if (ref.size() > 2 && ref[0] == '#' && (ref[1] == 'x' || ref[1] == 'X')) code = std::strtol(ref.c_str() + 2, nullptr, 16);
        else if (ref.size() > 1 && ref[0] == '#') code = std::strtol(ref.c_str() + 1, nullptr, 10);
        else if (ref == "amp") code = '&';
        else if (ref == "lt") code = '<';
        else if (ref == "gt") code = '>';
        else if (ref == "quot") code = '"';
        if (code >= 0 && code < 0x80) text += static_cast<char>(code);
        else if (code >= 0x80 && code < 0x800) text += static_cast<char>(0xC0 | (code >> 6)), text += static_cast<char>(0x80 | (code & 0x3F));
        else if (code >= 0x800) text += static_cast<char>(0xE0 | (code >> 12)), text += static_cast<char>(0x80 | ((code >> 6) & 0x3F)), text += static_cast<char>(0x80 | (code & 0x3F));
        i = semi;
      } else if (!in_tag && c != '\n') {
        text += c;
      }
    }
    out.push_back(text);
    pos = end;
  }
  return out;
}

struct ImageCanvas::State {
  std::unique_lock<std::mutex> lock{plplotLock()};
  double dpi = 90;
  int width = 0, height = 0;
};

ImageCanvas::ImageCanvas(RgbImage& image) : state_(std::make_unique<State>()) {
  if (image.width < 2 || image.height < 2) throw Error("ImageCanvas: empty image");
  state_->width = image.width, state_->height = image.height;
  requireDevice("memcairo");
  plsdev("memcairo");
  plsmem(image.width, image.height, image.rgb.data());
  plinit();
  pladv(0);
  state_->dpi = devicePixelsPerInch();
  plscmap0n(kFirstSeries + 1);
  plvpor(0, 1, 0, 1);
  plwind(0, image.width, image.height, 0);
}

ImageCanvas::~ImageCanvas() { plend(); }

void ImageCanvas::text(double x, double y, const std::string& s, double height_px, Rgb colour, double align) {
  setColour(kFirstSeries, colour);
  plcol0(kFirstSeries);
  plschr(charMm(height_px, state_->dpi), 1.0);
  // plptex puts the text's vertical centre at y.
  plptex(x, y - 0.5 * height_px, 1, 0, align, escaped(s).c_str());
}

void ImageCanvas::line(double x0, double y0, double x1, double y1, Rgb colour, double width) {
  setColour(kFirstSeries, colour);
  plcol0(kFirstSeries);
  plwidth(width);
  pljoin(x0, y0, x1, y1);
  plwidth(1.0);
}

void ImageCanvas::rectangle(double x0, double y0, double x1, double y1, Rgb colour, double width) {
  setColour(kFirstSeries, colour);
  plcol0(kFirstSeries);
  plwidth(width);
  const PLFLT xs[5] = {x0, x1, x1, x0, x0}, ys[5] = {y0, y0, y1, y1, y0};
  plline(5, xs, ys);
  plwidth(1.0);
}

void ImageCanvas::fill(double x0, double y0, double x1, double y1, Rgb colour) {
  setColour(kFirstSeries, colour);
  plcol0(kFirstSeries);
  PLFLT xs[4] = {x0, x1, x1, x0}, ys[4] = {y0, y0, y1, y1};
  plfill(4, xs, ys);
}

void ImageCanvas::axes(double x0, double y0, double x1, double y1, double left, double right, double bottom,
                       double top, const std::string& x_label, const std::string& y_label, Rgb colour,
                       double height_px) {
  const double W = state_->width, H = state_->height;
  setColour(kFirstSeries, colour);
  plcol0(kFirstSeries);
  plschr(charMm(height_px, state_->dpi), 1.0);
  plvpor(x0 / W, x1 / W, 1 - y1 / H, 1 - y0 / H);
  plwind(left, right, bottom, top);
  plbox("bcnst", 0, 0, "bcnstv", 0, 0);
  plmtex("b", 2.8, 0.5, 0.5, escaped(x_label).c_str());
  plmtex("l", 3.6, 0.5, 0.5, escaped(y_label).c_str());
  plvpor(0, 1, 0, 1);
  plwind(0, W, H, 0);
}

}  // namespace pcl_smac
