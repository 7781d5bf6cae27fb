// smac_average_models: a uniform average of the weights of several model files of one
// architecture and sensor (a "model soup"), written as a new model file whose notes name the
// averaged files (docs/network.md, "Weight averages").
#include <cstdio>

#include <boost/program_options.hpp>

#include "common/parse_options.h"
#include "common/tool_main.h"
#include "pcl_smac/core/class_config.h"
#include "pcl_smac/net/weight_average.h"

namespace po = boost::program_options;
using namespace pcl_smac;

int main(int argc, char** argv) {
  return tools::runTool("smac_average_models", [&]() {
    std::vector<std::string> models;
    std::string out;
    po::options_description opts("Usage: smac_average_models A.smac B.smac [...] --out AVERAGE.smac");
    opts.add_options()("help,h", "show this help")
        ("models", po::value(&models)->multitoken(), "model files to average (same architecture, sensor and input)")
        ("out", po::value(&out), "model file to write");
    po::positional_options_description pos;
    pos.add("models", -1);
    const std::optional<po::variables_map> vm = tools::parseOptions(argc, argv, opts, &pos);
    if (!vm) return 0;
    if (models.size() < 2 || out.empty()) throw tools::UsageError{"need at least two MODEL.smac files and --out FILE"};
    for (const std::string& m : models) tools::refuseOverwrite(m, out);
    net::LoadedModel average = net::averageModels(models, ClassConfig::loadDefault().numClasses());
    net::saveModel(out, average.net, average.info);
    std::printf("wrote %s: the mean of %zu models' weights\n", out.c_str(), models.size());
    return 0;
  });
}
