#include "pcl_smac/net/training_plot.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "pcl_smac/core/error.h"

namespace pcl_smac::net {
namespace {

// The columns of csvHeader().
enum Column { kStep, kLr, kTotal, kWce, kLovasz, kTv, kOffset, kRepel, kAttract, kPq, kPqThings, kPqStuff, kMiou, kSeconds, kColumns };

std::vector<double> parseRow(const std::string& row) {
  std::vector<double> v;
  std::stringstream s(row);
  std::string cell;
  while (std::getline(s, cell, ',')) v.push_back(cell.empty() ? NAN : std::atof(cell.c_str()));
  if (!row.empty() && row.back() == ',') v.push_back(NAN);
  if (v.size() < kColumns) throw Error("training log: a row with " + std::to_string(v.size()) + " of " +
                                       std::to_string(static_cast<int>(kColumns)) + " columns: '" + row + "'");
  return v;
}

PlotSeries series(const std::vector<std::vector<double>>& data, int column, const std::string& name, Rgb colour,
                  bool markers = false) {
  PlotSeries s{name, {}, {}, colour, markers};
  for (const auto& d : data)
    if (std::isfinite(d[column])) s.x.push_back(d[kStep]), s.y.push_back(d[column]);
  return s;
}

}  // namespace

PlotFigure trainingFigure(const std::vector<std::string>& rows, const std::string& run) {
  std::vector<std::vector<double>> data;
  for (const std::string& r : rows) data.push_back(parseRow(r));
  PlotFigure f;
  f.title = "training run " + run + " (" + std::to_string(rows.size()) + " log rows)";
  PlotPanel losses{"losses (means over each log interval)", "step", "loss (log scale)", true, NAN, NAN, {}};
  losses.series = {series(data, kTotal, "total", {0, 0, 0}),         series(data, kWce, "weighted CE", {214, 39, 40}),
                   series(data, kLovasz, "Lovasz", {31, 119, 180}),   series(data, kTv, "TV", {44, 160, 44}),
                   series(data, kOffset, "offset", {255, 127, 14}),   series(data, kRepel, "repel", {148, 103, 189}),
                   series(data, kAttract, "attract", {127, 127, 127})};
  PlotPanel scores{"validation (simulated held-out scans)", "step", "score (fraction)", false, 0.0, 1.0, {}};
  scores.series = {series(data, kPq, "PQ", {0, 0, 0}, true), series(data, kPqThings, "PQ-things", {214, 39, 40}, true),
                   series(data, kPqStuff, "PQ-stuff", {31, 119, 180}, true),
                   series(data, kMiou, "mIoU", {44, 160, 44}, true)};
  PlotPanel lr{"learning rate (SGD)", "step", "learning rate (log scale)", true, NAN, NAN, {}};
  lr.series = {series(data, kLr, "learning rate", {0, 0, 0})};
  f.panels = {losses, scores, lr};
  return f;
}

void writeTrainingPlot(const std::string& png_path, const std::string& svg_path, const std::vector<std::string>& rows,
                       const std::string& run) {
  writePlot(trainingFigure(rows, run), png_path, svg_path);
}

}  // namespace pcl_smac::net
