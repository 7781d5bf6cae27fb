// smac_plot_training: the chart of a training log (RUN/log.csv of smac_train) as PNG and
// SVG, the same chart smac_train writes as curves.png at the end of a run; for logs of
// runs that were stopped, or to redraw docs/model_training_curves.png.
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>

#include <boost/program_options.hpp>

#include "common/parse_options.h"
#include "common/tool_main.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/read_file.h"
#include "pcl_smac/net/trainer.h"
#include "pcl_smac/net/training_plot.h"

namespace po = boost::program_options;
using namespace pcl_smac;

int main(int argc, char** argv) {
  return tools::runTool("smac_plot_training", [&]() {
    std::string log, png, svg, title;
    po::options_description opts("Usage: smac_plot_training LOG.csv OUT.png [--svg OUT.svg] [--title RUN]");
    opts.add_options()("help,h", "show this help")
        ("log", po::value(&log), "training log (log.csv of a smac_train run directory)")
        ("output", po::value(&png), "PNG to write")
        ("svg", po::value(&svg), "SVG twin to write (default: OUT.png with .svg)")
        ("title", po::value(&title), "run name in the title (default: the log's directory name)");
    po::positional_options_description pos;
    pos.add("log", 1).add("output", 1);
    const std::optional<po::variables_map> vm = tools::parseOptions(argc, argv, opts, &pos);
    if (!vm) return 0;
    if (log.empty() || png.empty()) throw tools::UsageError{"need LOG.csv and OUT.png"};
    if (svg.empty()) svg = std::filesystem::path(png).replace_extension(".svg").string();
    for (const std::string& out : {png, svg}) tools::refuseOverwrite(log, out);
    if (title.empty()) title = std::filesystem::absolute(log).parent_path().filename().string();
    std::istringstream text(readWholeFile(log, "training log"));
    std::string row;
    if (!std::getline(text, row) || row != net::csvHeader())
      throw fileError(log, "not a smac_train log (the first line is not '" + net::csvHeader() + "')");
    std::vector<std::string> rows;
    while (std::getline(text, row))
      if (!row.empty()) rows.push_back(row);
    if (rows.empty()) throw fileError(log, "no rows after the header");
    try {
      net::writeTrainingPlot(png, svg, rows, title);
    } catch (const Error& e) {
      throw fileError(log, e.what());
    }
    std::printf("%s: %zu rows; wrote %s and %s\n", log.c_str(), rows.size(), png.c_str(), svg.c_str());
    return 0;
  });
}
