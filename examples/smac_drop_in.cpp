// The drop-in call, as a PCL user writes it: a PCD in, a labelled PCD out (written under
// a temporary name and renamed, never over the input).
#include <csignal>
#include <cstdio>
#include <exception>

#include <pcl/io/pcd_io.h>
#include <pcl_smac/core/io/atomic_file.h>
#include <pcl_smac/core/io/formats.h>
#include <pcl_smac/smac_panoptic_segmentation.h>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s IN.pcd OUT.pcd\n", argv[0]);
    return 2;
  }
  std::signal(SIGXFSZ, SIG_IGN);  // a full disk (ulimit -f) is a failed write, not a kill
  if (pcl_smac::samePath(argv[1], argv[2])) {
    std::fprintf(stderr, "smac_drop_in: error: %s: would overwrite the input\n", argv[2]);
    return 1;
  }
  pcl::PointCloud<pcl::PointXYZI>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZI>);
  try {  // pcl_smac's reader checks the header first (PCL's own crashes on an empty file)
    pcl_smac::readPcd(argv[1], *cloud);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "smac_drop_in: error: %s\n", e.what());
    return 1;
  }
  pcl::SMACPanopticSegmentation<pcl::PointXYZI> seg;  // the shipped model, all cores
  seg.setInputCloud(cloud);
  pcl::PointCloud<pcl::PointXYZL> labels;  // label = semantic id | instance << 16
  std::vector<pcl::PointIndices> instances;
  seg.segment(labels, instances);
  if (labels.size() != cloud->size()) {  // the reason was printed by PCL_ERROR
    std::fprintf(stderr, "smac_drop_in: error: %s: segmentation failed\n", argv[1]);
    return 1;
  }
  std::printf("%zu points, %zu instances\n", labels.size(), instances.size());
  try {
    pcl_smac::writeViaTemporary(argv[2], [&](const std::string& tmp) {
      return pcl::io::savePCDFileBinaryCompressed(tmp, labels) >= 0;
    });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "smac_drop_in: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
