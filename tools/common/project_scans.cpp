#include "common/project_scans.h"

#include "common/progress_bar.h"
#include "common/tool_main.h"
#include "pcl_smac/core/io/formats.h"

namespace pcl_smac::tools {

ProjectedScans projectScans(const std::vector<std::string>& roots, const RangeProjection& projection,
                            const std::string& out,
                            const ProjectedScansCallback& each) {
  ProjectedScans s;
  for (const auto& root : roots) {
    const auto files = listScanFiles(root);
    ProgressBar bar("projecting " + root, files.size(), "scan");
    for (const ScanFile& f : files) {
      refuseOverwrite(f.scan, out);
      Cloud cloud;
      readCloud(f.scan, cloud);
      s.images.push_back(projection.project(cloud));
      if (each) each(f, cloud, s.images.back());
      bar.advance();
    }
    bar.finish();
    s.names += (s.names.empty() ? "" : ", ") + root + " (" + std::to_string(files.size()) + ")";
  }
  return s;
}

}  // namespace pcl_smac::tools
