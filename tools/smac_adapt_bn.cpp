// smac_adapt_bn: AdaBN for a model file. Re-estimates the network's BatchNorm statistics
// on unlabelled real scans of the target sensor and writes a new model file whose notes
// record the scans used (docs/network.md, "BatchNorm adaptation").
#include <cstdio>
#include <sstream>

#include <boost/program_options.hpp>

#include "common/parse_options.h"
#include "common/project_scans.h"
#include "common/tool_main.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/range/range_projection.h"
#include "pcl_smac/net/batchnorm_adaptation.h"
#include "pcl_smac/net/model_io.h"

namespace po = boost::program_options;
using namespace pcl_smac;

int main(int argc, char** argv) {
  return tools::runTool("smac_adapt_bn", [&]() {
    std::string model, out;
    std::vector<std::string> roots;
    int threads = 2;
    po::options_description opts("Usage: smac_adapt_bn MODEL.smac --scans ROOT [ROOT ...] --out ADAPTED.smac");
    opts.add_options()("help,h", "show this help")
        ("model", po::value(&model), "model file to adapt")
        ("scans", po::value(&roots)->multitoken(), "unlabelled scans of the target sensor (any layout smac_infer reads, or a folder of .bin / .pcd)")
        ("out", po::value(&out), "adapted model file to write")
        ("threads", po::value(&threads)->default_value(2), "LibTorch threads");
    po::positional_options_description pos;
    pos.add("model", 1);
    const std::optional<po::variables_map> vm = tools::parseOptions(argc, argv, opts, &pos);
    if (!vm) return 0;
    if (model.empty() || out.empty() || roots.empty()) throw tools::UsageError{"need MODEL.smac, --scans ROOT and --out FILE"};
    tools::refuseOverwrite(model, out);
    torch::set_num_threads(threads);
    net::LoadedModel loaded = net::readModel(model, ClassConfig::loadDefault().numClasses());
    const RangeProjection projection(loaded.info.sensor);
    const tools::ProjectedScans scans = tools::projectScans(roots, projection, out);
    net::adaptBatchNorm(loaded.net, scans.images, loaded.info);
    loaded.info.notes["adabn"] = std::to_string(scans.images.size()) + " scans of " + scans.names;
    loaded.info.notes["adabn_from"] = model;
    net::saveModel(out, loaded.net, loaded.info);
    std::printf("wrote %s: BatchNorm statistics of %s re-estimated on %zu scans\n", out.c_str(), model.c_str(), scans.images.size());
    return 0;
  });
}
