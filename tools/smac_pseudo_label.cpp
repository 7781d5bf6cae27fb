// smac_pseudo_label: pseudo-labels unlabelled scans with a model, for self-training.
// Every scan goes through the whole pipeline (network, SMA, BFS, KNN vote), as smac_infer, once;
// points whose pixel's class probability is below --min-confidence are left unlabelled
// (raw id 0, which training ignores). Writes the flat layout smac_train --finetune reads:
// OUT/velodyne/NNNNNN.bin (the scan as read) and OUT/labels/NNNNNN.label, plus
// OUT/sources.txt (which input each number came from, and the share of points kept).
// Resumable: a scan whose label file exists is skipped; files are written atomically.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <boost/program_options.hpp>

#include "common/parse_options.h"
#include "common/progress_bar.h"
#include "common/tool_main.h"
#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/atomic_file.h"
#include "pcl_smac/core/io/dataset.h"
#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/core/pipeline/panoptic_pipeline.h"
#include "pcl_smac/core/range/range_projection.h"
#include "pcl_smac/net/net_backend.h"

namespace po = boost::program_options;
using namespace pcl_smac;

namespace {
/// The network behind the pipeline, keeping the per-pixel confidence of the last prediction,
/// so that pseudo-labelling runs the network once per scan.
class ConfidenceRecorder : public SemanticBackend {
 public:
  explicit ConfidenceRecorder(std::shared_ptr<SemanticBackend> inner) : inner_(std::move(inner)) {}
  std::string name() const override { return inner_->name(); }
  SensorParams sensor() const override { return inner_->sensor(); }
  PixelPrediction predict(const RangeImage& image) override {
    PixelPrediction p = inner_->predict(image);
    last_confidence_ = p.confidence;
    return p;
  }
  bool hasSmaHead() const override { return inner_->hasSmaHead(); }
  std::vector<float> smaAttentionLogits(const std::vector<float>& cell_features, std::size_t n) override {
    return inner_->smaAttentionLogits(cell_features, n);
  }
  void setNumberOfThreads(int threads) override { inner_->setNumberOfThreads(threads); }
  const std::vector<float>& lastConfidence() const { return last_confidence_; }

 private:
  std::shared_ptr<SemanticBackend> inner_;
  std::vector<float> last_confidence_;
};

std::string numbered(int index) {
  char name[16];
  std::snprintf(name, sizeof name, "%06d", index);
  return name;
}
}  // namespace

int main(int argc, char** argv) {
  return tools::runTool("smac_pseudo_label", [&]() {
    std::string model, out;
    std::vector<std::string> roots;
    double min_confidence = 0.9;
    int threads = 2;
    po::options_description opts("Usage: smac_pseudo_label MODEL.smac --scans ROOT [ROOT ...] --out DIR [options]");
    opts.add_options()("help,h", "show this help")
        ("model", po::value(&model), "model file that labels the scans")
        ("scans", po::value(&roots)->multitoken(),
         "unlabelled scans (any layout smac_infer reads, or a folder of .bin / .pcd); labels beside them are not read")
        ("out", po::value(&out), "output directory (flat layout: velodyne/, labels/, sources.txt)")
        ("min-confidence", po::value(&min_confidence)->default_value(0.9),
         "softmax probability a point's pixel needs for its label to be kept (0-1; 0 keeps every label)")
        ("threads", po::value(&threads)->default_value(2), "LibTorch threads");
    po::positional_options_description pos;
    pos.add("model", 1);
    const std::optional<po::variables_map> vm = tools::parseOptions(argc, argv, opts, &pos);
    if (!vm) return 0;  // --help
    if (model.empty() || out.empty() || roots.empty()) throw tools::UsageError{"need MODEL.smac, --scans ROOT and --out DIR"};
    if (!(min_confidence >= 0.0 && min_confidence <= 1.0))
      throw tools::UsageError{"--min-confidence must be in [0, 1]"};
    for (const auto& root : roots)
      if (samePath(out, root)) throw fileError(out, "the output directory must not be an input root (" + root + ")");
    if (std::filesystem::exists(out) && !std::filesystem::is_directory(out))
      throw fileError(out, "exists and is not a directory");

    const ClassConfig classes = ClassConfig::loadDefault();
    auto loaded = net::readModel(model, classes.numClasses());
    const net::ModelInfo info = loaded.info;
    net::NetInferenceOptions options;
    options.confidence = true;
    auto backend = std::make_shared<ConfidenceRecorder>(std::make_shared<net::NetBackend>(std::move(loaded), model, options));
    backend->setNumberOfThreads(threads);
    const PanopticPipeline pipeline(backend, classes, net::pipelineParams(info), info.sensor);
    const RangeProjection projection(info.sensor);

    std::vector<ScanFile> files;
    for (const auto& root : roots)
      for (const ScanFile& f : listScanFiles(root)) files.push_back(f);
    std::filesystem::create_directories(out + "/velodyne");
    std::filesystem::create_directories(out + "/labels");
    std::ostringstream sources;
    sources << "# number  input scan  points  share labelled (min confidence " << min_confidence << ", model " << model
            << ")\n";
    long long kept_total = 0, points_total = 0;
    tools::ProgressBar bar("pseudo-labelling", files.size(), "scan");
    for (std::size_t k = 0; k < files.size(); ++k) {
      const std::string stem = numbered(static_cast<int>(k));
      const std::string scan_path = out + "/velodyne/" + stem + ".bin";
      const std::string label_path = out + "/labels/" + stem + ".label";
      tools::refuseOverwrite(files[k].scan, scan_path);
      Cloud cloud;
      readCloud(files[k].scan, cloud);
      std::vector<std::uint32_t> labels;
      if (std::filesystem::exists(label_path)) {
        labels = readLabels(label_path, static_cast<long long>(cloud.size()));
      } else {
        labels = pipeline.segment(cloud).labels;
        // The pipeline's projection again (cheap), for each point's pixel; the network ran once.
        const RangeImage image = projection.project(cloud, threads);
        const std::vector<float>& pixel_confidence = backend->lastConfidence();
        for (std::size_t i = 0; i < labels.size(); ++i) {
          const std::int32_t pixel = image.point_pixel[i];
          const float confidence = pixel >= 0 ? pixel_confidence[static_cast<std::size_t>(pixel)] : 0.0f;
          if (confidence < min_confidence) labels[i] = 0;
        }
        writeBin(scan_path, cloud);  // first: a label file marks a finished scan
        writeLabels(label_path, labels);
      }
      long long kept = 0;
      for (std::uint32_t l : labels) kept += (l & 0xFFFFu) != 0;
      kept_total += kept;
      points_total += static_cast<long long>(labels.size());
      char line[64];
      std::snprintf(line, sizeof line, "  %zu  %.3f\n", labels.size(),
                    labels.empty() ? 0.0 : static_cast<double>(kept) / static_cast<double>(labels.size()));
      sources << stem << "  " << files[k].scan << line;
      bar.advance();
    }
    bar.finish();
    const std::string text = sources.str();
    writeFileAtomic(out + "/sources.txt", text.data(), text.size());
    std::printf("wrote %zu pseudo-labelled scans to %s: %.3f of %lld points labelled (min confidence %.2f)\n",
                files.size(), out.c_str(),
                points_total ? static_cast<double>(kept_total) / static_cast<double>(points_total) : 0.0, points_total,
                min_confidence);
    return 0;
  });
}
