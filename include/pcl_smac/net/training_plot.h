#pragma once
/// \file training_plot.h
/// The chart of a training log (log.csv rows), drawn with PLplot (core/eval/plot.h): the loss
/// terms against the step on a log scale, the validation scores (PQ, PQ-things, PQ-stuff,
/// mIoU) on [0, 1] against the step, and the learning rate on a log scale; a title naming
/// the run, axes with units, a legend per panel.

#include <string>
#include <vector>

#include "pcl_smac/core/eval/plot.h"

namespace pcl_smac::net {

/// The chart of CSV rows (without the header) in the format of csvHeader(), titled with
/// `run` (e.g. the run directory). Throws pcl_smac::Error for a row with too few columns.
PlotFigure trainingFigure(const std::vector<std::string>& rows, const std::string& run);
/// Writes it as PNG to `png_path` and as SVG to `svg_path` (atomically).
void writeTrainingPlot(const std::string& png_path, const std::string& svg_path,
                       const std::vector<std::string>& rows, const std::string& run);

}  // namespace pcl_smac::net
