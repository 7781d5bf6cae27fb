// smac_project: projects a scan (.bin or .pcd) onto a sensor's range image and writes it
// as a PNG figure: depth on top and, when labels are given, the class colours below, with a
// title, axes and keys; OUT_text.txt holds the figure's texts, OUT_key.csv its class key.
#include <cstdio>
#include <optional>

#include <boost/program_options.hpp>

#include "common/scan_limit_options.h"
#include "common/parse_options.h"
#include "common/tool_main.h"
#include "pcl_smac/core/io/atomic_file.h"
#include "pcl_smac/core/io/data_paths.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/eval/image_output.h"
#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/eval/panoptic_figure.h"
#include "pcl_smac/core/eval/range_figure.h"
#include "pcl_smac/core/range/range_projection.h"

namespace po = boost::program_options;
using namespace pcl_smac;

int main(int argc, char** argv) {
  return tools::runTool("smac_project", [&]() {
    std::string input, output, labels_path, sensor_name, config_path;
    int row_scale = 4;
    po::options_description opts("Usage: smac_project IN.(bin|pcd) OUT.png [options]");
    opts.add_options()("help,h", "show this help")
        ("input", po::value(&input), "scan to project (.bin or .pcd)")
        ("output", po::value(&output), "PNG to write")
        ("labels", po::value(&labels_path), "SemanticKITTI .label file for the class-colour panel")
        ("sensor", po::value(&sensor_name)->default_value("hdl64"), "sensor preset or sensor YAML file")
        ("config", po::value(&config_path), "class YAML (default: the bundled semantic-kitti.yaml)")
        ("row-scale", po::value(&row_scale)->default_value(4), "repeat each image row this many times");
    ScanLimits limits;
    tools::addScanLimitOptions(opts, limits);
    po::positional_options_description pos;
    pos.add("input", 1).add("output", 1);
    const std::optional<po::variables_map> vm = tools::parseOptions(argc, argv, opts, &pos);
    if (!vm) return 0;  // --help
    if (input.empty() || output.empty()) throw tools::UsageError{"need IN and OUT.png"};
    if (row_scale < 1 || row_scale > 64) throw tools::UsageError{"--row-scale must be in 1..64"};
    const std::string text_path = tools::withSuffix(output, "_text.txt"), key_path = tools::withSuffix(output, "_key.csv");
    for (const std::string& out : {output, text_path, key_path}) {
      tools::refuseOverwrite(input, out);
      if (!labels_path.empty()) tools::refuseOverwrite(labels_path, out);
    }

    Cloud cloud;
    readCloud(input, cloud, limits);
    const RangeProjection projection(SensorParams::fromNameOrFile(sensor_name));
    const RangeImage image = projection.project(cloud);
    const SensorParams& sensor = projection.sensor();
    RangeFigureOptions fo;
    fo.title = input + " projected on " + sensor.name + " (" + std::to_string(image.width) + " x " +
               std::to_string(image.height) + ")";
    fo.row_scale = row_scale;
    std::vector<RangeFigurePanel> panels{{"depth", colorizeRange(image)}};
    if (!labels_path.empty()) {
      const ClassConfig config = config_path.empty() ? ClassConfig::loadDefault() : ClassConfig::load(config_path);
      const auto labels = readLabels(labels_path, static_cast<long long>(cloud.size()), limits);
      panels.push_back({"class of the point in each pixel (" + labels_path + ")",
                        colorizeRawLabels(image, pixelRawClasses(image, labels), config)});
      fo.classes = classKey(labels, config);
    }
    // The PNG first: the largest file fails first when the disk is full, leaving nothing.
    RangeFigure figure;
    try {
      figure = renderRangeFigure(panels, fo);
    } catch (const Error& e) {
      throw fileError(output, e.what());  // the figure cannot be drawn, so this output cannot be written
    }
    writeRangeFigure(figure, output, text_path);
    if (!fo.classes.empty()) {
      const std::string csv = classKeyCsv(fo.classes);
      writeFileAtomic(key_path, csv.data(), csv.size());
      std::printf("classes (points of the scan):\n");
      for (const ClassKeyEntry& e : fo.classes) std::printf("  %-20s %zu\n", e.name.c_str(), e.points);
    }
    std::size_t occupied = 0;
    for (auto i : image.pixel_point) occupied += i >= 0;
    std::printf("%s: %zu points -> %d x %d image, %zu pixels occupied (%.1f%%), %zu points lost their pixel, "
                "%zu skipped (NaN/Inf/origin), %zu outside the vertical field of view\n",
                input.c_str(), cloud.size(), image.height, image.width, occupied,
                100.0 * occupied / image.pixelCount(), image.lost_points.size(), image.skipped_points,
                image.out_of_fov_points);
    std::printf("wrote %s and %s%s\n", output.c_str(), text_path.c_str(),
                labels_path.empty() ? "" : (" and " + key_path).c_str());
    return 0;
  });
}
