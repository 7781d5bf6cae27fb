// PanopticParams from YAML (declared in panoptic_pipeline.h).
#include <functional>
#include <string>

#include <yaml-cpp/yaml.h>

#include "pcl_smac/core/io/read_file.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/pipeline/panoptic_pipeline.h"
#include "core/io/yaml_fields.h"

namespace pcl_smac {
namespace {

template <typename T>
void readInto(const YAML::Node& node, const std::string& key, T& value, const std::string& source) {
  value = detail::yamlAs<T>(node, key, source);
}

void readSection(const YAML::Node& node, const std::string& section, const std::string& source,
                 const std::function<bool(const std::string&, const YAML::Node&)>& handle) {
  const detail::YamlMap map(node, section, source);
  for (const auto& e : map.entries())
    if (!handle(e.name, e.value)) throw fileError(source, "unknown key '" + section + "." + e.name + "'");
}

}  // namespace

PanopticParams PanopticParams::parse(const std::string& yaml_text, const std::string& source,
                                     const PanopticParams& base) {
  const YAML::Node root = detail::loadYaml(yaml_text, source);
  PanopticParams p = base;
  if (!root || root.IsNull()) return p;
  const detail::YamlMap keys(root, "", source);
  // One radius asked for, none per class: that radius for every class.
  if (keys.has("bfs_radius") && !keys.has("bfs_radius_by_class")) p.instance.bfs_radius_by_class.clear();
  if (keys.has("sma_kernel") && !keys.has("sma_kernel_by_class")) p.instance.sma_kernel_by_class.clear();  // likewise
  for (const auto& entry : keys.entries()) {
    const std::string& key = entry.name;
    const YAML::Node& v = entry.value;
    if (key == "backend") readInto(v, key, p.instance.backend, source);
    else if (key == "cell_size") readInto(v, key, p.instance.sma.cell_size, source);
    else if (key == "sma_kernel") readInto(v, key, p.instance.sma.kernel_size, source);
    else if (key == "sma_kernel_by_class") {
      p.instance.sma_kernel_by_class.clear();
      readSection(v, key, source, [&](const std::string& k, const YAML::Node& n) {
        readInto(n, key + "." + k, p.instance.sma_kernel_by_class[k], source);
        return true;
      });
    }
    else if (key == "bfs_radius") readInto(v, key, p.instance.bfs_radius, source);
    else if (key == "bfs_radius_by_class") {
      p.instance.bfs_radius_by_class.clear();
      readSection(v, key, source, [&](const std::string& k, const YAML::Node& n) {
        readInto(n, key + "." + k, p.instance.bfs_radius_by_class[k], source);
        return true;
      });
    }
    else if (key == "max_bev_cells") {
      long long cells = 0;  // read signed: yaml-cpp may wrap "-5" into a huge unsigned value
      readInto(v, key, cells, source);
      if (cells < 0) throw fileError(source, "key 'max_bev_cells' must be >= 0 (0 = no limit)");
      p.instance.max_bev_cells = static_cast<std::size_t>(cells);
    }
    else if (key == "euclidean_tolerance") readInto(v, key, p.instance.euclidean_tolerance, source);
    else if (key == "cluster_in_3d") readInto(v, key, p.instance.cluster_in_3d, source);
    else if (key == "per_class") readInto(v, key, p.instance.per_class, source);
    else if (key == "min_points_per_instance") readInto(v, key, p.min_points_per_instance, source);
    else if (key == "vote_min_share") {
      readInto(v, key, p.vote_min_share, source);
      if (!(p.vote_min_share >= 0 && p.vote_min_share <= 1))
        throw fileError(source, "key 'vote_min_share' must be in [0, 1]");
    }
    else if (key == "use_knn") readInto(v, key, p.use_knn, source);
    else if (key == "knn_lost_points_only") readInto(v, key, p.knn_lost_points_only, source);
    else if (key == "knn")
      readSection(v, key, source, [&](const std::string& k, const YAML::Node& n) {
        if (k == "k") readInto(n, key + "." + k, p.knn.k, source);
        else if (k == "window") readInto(n, key + "." + k, p.knn.window, source);
        else if (k == "sigma") readInto(n, key + "." + k, p.knn.sigma, source);
        else if (k == "cutoff") readInto(n, key + "." + k, p.knn.cutoff, source);
        else return false;
        return true;
      });
    else if (key == "hdbscan")
      readSection(v, key, source, [&](const std::string& k, const YAML::Node& n) {
        if (k == "min_cluster_size") readInto(n, key + "." + k, p.instance.hdbscan.min_cluster_size, source);
        else if (k == "min_samples") readInto(n, key + "." + k, p.instance.hdbscan.min_samples, source);
        else if (k == "allow_single_cluster") readInto(n, key + "." + k, p.instance.hdbscan.allow_single_cluster, source);
        else if (k == "cluster_selection_epsilon") readInto(n, key + "." + k, p.instance.hdbscan.cluster_selection_epsilon, source);
        else return false;
        return true;
      });
    else if (key == "meanshift")
      readSection(v, key, source, [&](const std::string& k, const YAML::Node& n) {
        if (k == "bandwidth") readInto(n, key + "." + k, p.instance.mean_shift.bandwidth, source);
        else if (k == "max_iterations") readInto(n, key + "." + k, p.instance.mean_shift.max_iterations, source);
        else if (k == "min_bin_freq") readInto(n, key + "." + k, p.instance.mean_shift.min_bin_freq, source);
        else return false;
        return true;
      });
    else throw fileError(source, "unknown key '" + key + "'");
  }
  return p;
}

PanopticParams PanopticParams::parse(const std::string& yaml_text, const std::string& source) {
  return parse(yaml_text, source, PanopticParams());
}

PanopticParams PanopticParams::load(const std::string& path) {
  return parse(readWholeFile(path, "pipeline parameters file"), path);
}

}  // namespace pcl_smac
