// smac_screenshot: renders a coloured PointXYZRGBL PCD (smac_segment --color) with PCL's
// visualiser, the renderer pcl_viewer uses, and saves a PNG; run it under Xvfb on a
// machine without a display (scripts/pcl_viewer_check.sh).
#include <algorithm>
#include <csignal>
#include <cstdio>
#include <exception>
#include <fstream>
#include <string>

#include <pcl/io/pcd_io.h>
#include <pcl/visualization/pcl_visualizer.h>

#include "pcl_smac/core/io/atomic_file.h"
#include "pcl_smac/core/io/formats.h"

namespace {
// A complete PNG ends with its IEND chunk; VTK's writer reports no write errors, so a
// full disk shows up as a file without it.
bool completePng(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in || in.tellg() < 12) return false;
  in.seekg(-12, std::ios::end);
  char tail[12];
  in.read(tail, 12);
  static const unsigned char iend[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
  return in && std::equal(tail, tail + 12, reinterpret_cast<const char*>(iend));
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s COLOURED.pcd OUT.png\n", argv[0]);
    return 2;
  }
  std::signal(SIGXFSZ, SIG_IGN);  // a full disk (ulimit -f) is a failed write, not a kill
  if (pcl_smac::samePath(argv[1], argv[2])) {
    std::fprintf(stderr, "smac_screenshot: error: %s: would overwrite the input\n", argv[2]);
    return 1;
  }
  try {  // pcl_smac's reader checks the header first (PCL's own crashes on an empty file)
    pcl_smac::Cloud check;
    pcl_smac::readPcd(argv[1], check);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "smac_screenshot: error: %s\n", e.what());
    return 1;
  }
  pcl::PointCloud<pcl::PointXYZRGBL>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZRGBL>);
  if (pcl::io::loadPCDFile(argv[1], *cloud) < 0) {
    std::fprintf(stderr, "smac_screenshot: error: %s: cannot read the PCD\n", argv[1]);
    return 1;
  }
  pcl::visualization::PCLVisualizer viewer("smac_screenshot");
  viewer.setSize(1600, 900);
  viewer.setBackgroundColor(0.05, 0.05, 0.05);
  const pcl::visualization::PointCloudColorHandlerRGBField<pcl::PointXYZRGBL> colours(cloud);
  viewer.addPointCloud<pcl::PointXYZRGBL>(cloud, colours, "scan");
  viewer.setPointCloudRenderingProperties(pcl::visualization::PCL_VISUALIZER_POINT_SIZE, 2, "scan");
  // Behind and above the sensor, looking forward (+x) and down.
  viewer.setCameraPosition(-28.0, 0.0, 22.0, 12.0, 0.0, 0.0, 0.55, 0.0, 0.83);
  viewer.spinOnce(200);
  try {
    pcl_smac::writeViaTemporary(argv[2], [&](const std::string& tmp) {
      viewer.saveScreenshot(tmp);
      return completePng(tmp);
    });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "smac_screenshot: error: %s\n", e.what());
    return 1;
  }
  std::printf("wrote %s (%zu points)\n", argv[2], cloud->size());
  return 0;
}
