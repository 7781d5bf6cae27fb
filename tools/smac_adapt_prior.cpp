// smac_adapt_prior: label-shift adaptation for a model file. Estimates the class priors of
// unlabelled scans of the target sensor by EM (Saerens et al.) from the network's
// temperature-calibrated posteriors, against the priors it implies on scans of its training
// distribution, and writes a new model file whose semantic head's bias carries the offsets
// (docs/network.md, "Class-prior adaptation").
#include <cstdio>
#include <string>

#include <boost/program_options.hpp>

#include "common/parse_options.h"
#include "common/project_scans.h"
#include "common/tool_main.h"
#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/dataset.h"
#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/core/pipeline/class_prior_shift.h"
#include "pcl_smac/core/range/range_projection.h"
#include "pcl_smac/net/class_prior_adaptation.h"
#include "pcl_smac/net/model_io.h"

namespace po = boost::program_options;
using namespace pcl_smac;

namespace {

std::string joined(const std::vector<float>& v) {
  std::string s;
  char buf[32];
  for (float x : v) {
    std::snprintf(buf, sizeof buf, "%s%.4f", s.empty() ? "" : " ", x);
    s += buf;
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  return tools::runTool("smac_adapt_prior", [&]() {
    std::string model, out, temperature_arg;
    std::vector<std::string> source_roots, target_roots;
    int threads = 2, max_iterations = 500;
    po::options_description opts(
        "Usage: smac_adapt_prior MODEL.smac --source SIM_ROOT [...] --scans ROOT [ROOT ...] --out ADAPTED.smac");
    opts.add_options()("help,h", "show this help")
        ("model", po::value(&model), "model file to adapt")
        ("source", po::value(&source_roots)->multitoken(), "scans of the model's training distribution (labelled simulated scans, e.g. from smac_simulate)")
        ("scans", po::value(&target_roots)->multitoken(), "unlabelled scans of the target sensor (any layout smac_infer reads, or a folder of .bin / .pcd)")
        ("out", po::value(&out), "adapted model file to write")
        ("temperature", po::value(&temperature_arg)->default_value("fit"), "softmax temperature of the posteriors: fit (on the source scans' labels) or a positive number")
        ("max-iterations", po::value(&max_iterations)->default_value(500), "EM iterations at most (1: the ratio of the mean posteriors)")
        ("threads", po::value(&threads)->default_value(2), "LibTorch threads");
    po::positional_options_description pos;
    pos.add("model", 1);
    const std::optional<po::variables_map> vm = tools::parseOptions(argc, argv, opts, &pos);
    if (!vm) return 0;
    if (model.empty() || out.empty() || source_roots.empty() || target_roots.empty())
      throw tools::UsageError{"need MODEL.smac, --source ROOT, --scans ROOT and --out FILE"};
    const bool fit = temperature_arg == "fit";
    double temperature = 1.0;
    if (!fit) {
      try {
        std::size_t used = 0;
        temperature = std::stod(temperature_arg, &used);
        if (used != temperature_arg.size() || !(temperature > 0)) throw std::invalid_argument("");
      } catch (const std::logic_error&) {
        throw tools::UsageError{"--temperature must be fit or a positive number, not '" + temperature_arg + "'"};
      }
    }
    if (max_iterations < 1) throw tools::UsageError{"--max-iterations must be at least 1"};
    tools::refuseOverwrite(model, out);
    torch::set_num_threads(threads);
    const ClassConfig classes = ClassConfig::loadDefault();
    net::LoadedModel loaded = net::readModel(model, classes.numClasses());
    const RangeProjection projection(loaded.info.sensor);

    // The source scans' labels, per occupied pixel, for the temperature fit.
    std::vector<int> source_ids;
    const auto read_labels = [&](const ScanFile& f, const Cloud& cloud, const RangeImage& image) {
      if (f.labels.empty()) throw fileError(f.scan, "has no .label file; --temperature fit needs labelled source scans");
      const auto ids = net::occupiedPixelTrainIds(image, readLabels(f.labels, static_cast<long long>(cloud.size())), classes);
      source_ids.insert(source_ids.end(), ids.begin(), ids.end());
    };
    const tools::ProjectedScans source =
        tools::projectScans(source_roots, projection, out, fit ? read_labels : tools::ProjectedScansCallback());
    const tools::ProjectedScans target = tools::projectScans(target_roots, projection, out);
    std::printf("running the network on %zu source and %zu target scans\n", source.images.size(), target.images.size());
    const ClassLogits source_logits = net::occupiedPixelLogits(loaded.net, source.images, loaded.info);
    const ClassLogits target_logits = net::occupiedPixelLogits(loaded.net, target.images, loaded.info);
    if (fit) temperature = fitTemperature(source_logits, source_ids);
    const std::vector<double> source_priors = meanPosterior(source_logits, temperature);
    const PriorShiftEstimate estimate = estimateTargetPriors(target_logits, source_priors, temperature, max_iterations);
    if (!estimate.converged && max_iterations > 1)
      std::fprintf(stderr, "smac_adapt_prior: EM stopped after %d iterations without converging\n", estimate.iterations);
    const std::vector<float> offsets = priorShiftLogitOffsets(source_priors, estimate.priors, temperature);
    const std::vector<double> before = meanPosterior(target_logits, temperature);

    std::printf("temperature %.4f (%s); EM %d iterations\n", temperature, fit ? "fitted on the source labels" : "given",
                estimate.iterations);
    std::printf("%-15s %10s %10s %10s %8s\n", "class", "source", "target", "estimated", "offset");
    for (int c = 0; c < classes.numClasses(); ++c)
      std::printf("%-15s %10.5f %10.5f %10.5f %8.3f\n", classes.trainName(c).c_str(), source_priors[c], before[c],
                  estimate.priors[c], offsets[c]);
    std::printf("(source and target: mean posterior; estimated: EM target priors)\n");

    net::addClassLogitOffsets(loaded.net, offsets);
    char t[32];
    std::snprintf(t, sizeof t, "%.4f", temperature);
    loaded.info.notes["prior_shift"] = std::to_string(target.images.size()) + " scans of " + target.names +
                                        "; source " + source.names + "; temperature " + t + "; EM " +
                                        std::to_string(estimate.iterations) + " iterations";
    loaded.info.notes["prior_shift_offsets"] = joined(offsets);
    loaded.info.notes["prior_shift_from"] = model;
    net::saveModel(out, loaded.net, loaded.info);
    std::printf("wrote %s: class logit offsets of %s for the priors of %zu scans\n", out.c_str(), model.c_str(),
                target.images.size());
    return 0;
  });
}
