// smac_segment: panoptic segmentation of one scan (.pcd or KITTI .bin) with
// pcl::SMACPanopticSegmentation; writes a PointXYZL PCD (label = raw id | instance << 16)
// and, with --color, a PointXYZRGBL PCD for pcl_viewer and a PNG figure (bird's-eye view
// with a class key, a scale and the sensor origin, the range view; with --labels the
// ground truth and the wrongly classified points beside it) with its key as CSV. Prints the
// points per class (the key's counts), the instances and the time.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>

#include <boost/program_options.hpp>

#include "common/parse_options.h"
#include "common/tool_main.h"
#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/core/eval/panoptic_evaluator.h"
#include "pcl_smac/core/eval/panoptic_figure.h"
#include "pcl_smac/core/eval/panoptic_render.h"
#include "pcl_smac/core/pipeline/oracle_backend.h"
#include "pcl_smac/smac_panoptic_segmentation.h"

namespace po = boost::program_options;
using namespace pcl_smac;

int main(int argc, char** argv) {
  return tools::runTool("smac_segment", [&]() {
    std::string input, output, backend, sensor, model, labels_path, params_path;
    unsigned threads = 0;
    po::options_description opts("Usage: smac_segment IN.(pcd|bin) OUT.pcd [options]");
    opts.add_options()("help,h", "show this help")
        ("input", po::value(&input), "scan to segment (.pcd or KITTI .bin)")
        ("output", po::value(&output), "labelled PointXYZL PCD to write")
        ("backend", po::value(&backend)->default_value("smac"), "instance backend: smac, bfs, hdbscan, meanshift, euclidean")
        ("sensor", po::value(&sensor), "sensor preset (hdl64, hdl32, vlp16, os1-128) or YAML (default: the model's)")
        ("model", po::value(&model), "model file (default: the shipped model)")
        ("labels", po::value(&labels_path), "ground-truth .label of IN: print PQ against it")
        ("oracle", "use the ground truth of --labels instead of the network (instance step alone)")
        ("params", po::value(&params_path), "pipeline parameters YAML (see docs/clustering.md)")
        ("color", "also write OUT_color.pcd (PointXYZRGBL), OUT.png (BEV, key, range view) and OUT_key.csv")
        ("outlines", "with --color: a box and the id around every instance in OUT.png")
        ("threads", po::value(&threads)->default_value(0), "threads for the network (0 = all cores)");
    po::positional_options_description pos;
    pos.add("input", 1).add("output", 1);
    const std::optional<po::variables_map> vm = tools::parseOptions(argc, argv, opts, &pos);
    if (!vm) return 0;  // --help
    if (input.empty() || output.empty()) throw tools::UsageError{"need IN and OUT.pcd"};
    if (vm->count("oracle") && labels_path.empty()) throw tools::UsageError{"--oracle needs --labels"};
    const bool color = vm->count("color") > 0;
    const std::string color_pcd = tools::withSuffix(output, "_color.pcd"), png = tools::withSuffix(output, ".png"),
                      key_csv = tools::withSuffix(output, "_key.csv");
    for (const std::string& out :
         color ? std::vector<std::string>{output, color_pcd, png, key_csv} : std::vector<std::string>{output}) {
      tools::refuseOverwrite(input, out);
      if (!labels_path.empty()) tools::refuseOverwrite(labels_path, out);
    }

    Cloud::Ptr cloud(new Cloud);
    readCloud(input, *cloud);
    const ClassConfig classes = ClassConfig::loadDefault();
    std::vector<std::uint32_t> truth;
    if (!labels_path.empty()) truth = readLabels(labels_path, static_cast<long long>(cloud->size()));

    pcl::SMACPanopticSegmentation<pcl::PointXYZI> seg;
    seg.setInputCloud(cloud);
    if (!params_path.empty()) seg.setParameters(PanopticParams::load(params_path));
    seg.setInstanceBackend(backend);
    seg.setNumberOfThreads(threads);
    if (!sensor.empty()) seg.setSensor(SensorParams::fromNameOrFile(sensor));
    if (!model.empty()) seg.setModelFile(model);
    if (vm->count("oracle"))
      seg.setSemanticBackend(std::make_shared<GroundTruthOracleBackend>(
          *cloud, truth, classes, sensor.empty() ? SensorParams::hdl64() : SensorParams::fromNameOrFile(sensor)));
    pcl::PointCloud<pcl::PointXYZL> labelled;
    std::vector<pcl::PointIndices> instances;
    const auto t0 = std::chrono::steady_clock::now();
    seg.segment(labelled, instances);
    const double wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (labelled.size() != cloud->size())
      throw Error(input + ": segmentation failed (see the message above)");
    writePcd(output, labelled);

    // Per-class counts and instances (the figure's key).
    const std::vector<std::uint32_t> labels = labelsOf(labelled);
    const std::vector<ClassKeyEntry> key = classKey(labels, classes, truth);
    std::printf("%s: %zu points, %zu instances (backend %s, semantics %s)\n", input.c_str(), cloud->size(),
                instances.size(), backend.c_str(), seg.getSemanticBackend()->name().c_str());
    std::printf("  %-20s %9s %9s%s\n", "class", "points", "instances", truth.empty() ? "" : "     truth");
    for (const ClassKeyEntry& e : key) {
      std::printf("  %-20s %9zu %9zu", e.name.c_str(), e.points, e.instances);
      if (!truth.empty()) std::printf(" %9zu", e.truth_points);
      std::printf("\n");
    }
    const PanopticResult& r = seg.getLastResult();
    char times[200];
    std::snprintf(times, sizeof times, "%.1f ms (projection %.1f, network %.1f, instances %.1f, labelling %.1f",
                  r.totalMs(), r.projection_ms, r.network_ms, r.instance_ms, r.labelling_ms);
    std::printf("time: %s; %.1f ms in segment())\n", times, wall_ms);
    if (!truth.empty()) {
      PanopticEvaluator eval(classes);
      eval.addScan(labels, truth, output, labels_path);
      const PanopticResults res = eval.results();
      std::printf("against %s: PQ %.4f, PQ-things %.4f, PQ-stuff %.4f, mIoU %.4f\n", labels_path.c_str(), res.pq,
                  res.pq_things, res.pq_stuff, res.miou);
    }
    std::printf("wrote %s\n", output.c_str());
    if (color) {
      pcl::PointCloud<pcl::PointXYZRGBL> colored;
      toColoredCloud(*cloud, labels, classes, colored);
      writePcd(color_pcd, colored);
      const RangeImage image = RangeProjection(seg.getSensor()).project(*cloud);
      PanopticFigureOptions fo;
      fo.title = std::filesystem::path(input).filename().string() + ": " + std::to_string(cloud->size()) +
                 " points, " + std::to_string(instances.size()) + " instances";
      fo.subtitle = "semantics " + seg.getSemanticBackend()->name() + ", backend " + backend + "; time " + times + ")";
      fo.instance_outlines = vm->count("outlines") > 0;
      writePanopticFigure(renderPanopticFigure(*cloud, labels, image, classes, fo, truth), png, key_csv);
      std::printf("wrote %s (pcl_viewer %s), %s and %s\n", color_pcd.c_str(), color_pcd.c_str(), png.c_str(),
                  key_csv.c_str());
    }
    return 0;
  });
}
