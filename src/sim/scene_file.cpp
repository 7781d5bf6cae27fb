// Scene files: SceneParams as a YAML mapping of its knobs by field name.
#include <iomanip>
#include <sstream>

#include "core/io/yaml_fields.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/atomic_file.h"
#include "pcl_smac/core/io/read_file.h"
#include "pcl_smac/sim/scene.h"

namespace pcl_smac::sim {
namespace {

struct NumberKnob {
  const char* name;
  double SceneParams::*field;
};
struct SwitchKnob {
  const char* name;
  bool SceneParams::*field;
};

// Every knob of SceneParams, in its declaration order.
#define PCL_SMAC_KNOB(name) NumberKnob{#name, &SceneParams::name}
constexpr NumberKnob kNumberKnobs[] = {
    PCL_SMAC_KNOB(thing_density), PCL_SMAC_KNOB(crowdedness), PCL_SMAC_KNOB(vegetation),
    PCL_SMAC_KNOB(moving_share), PCL_SMAC_KNOB(intersection_probability), PCL_SMAC_KNOB(curve_probability),
    PCL_SMAC_KNOB(extent), PCL_SMAC_KNOB(marked_parking_share), PCL_SMAC_KNOB(terraced_street_share),
    PCL_SMAC_KNOB(road_crossfall), PCL_SMAC_KNOB(curb_height_min), PCL_SMAC_KNOB(low_fence_share),
    PCL_SMAC_KNOB(foliage_depth_scatter), PCL_SMAC_KNOB(grass_height_scatter), PCL_SMAC_KNOB(grass_bump_height),
    PCL_SMAC_KNOB(grass_bump_scale), PCL_SMAC_KNOB(facade_bump_height), PCL_SMAC_KNOB(facade_bump_scale),
    PCL_SMAC_KNOB(stuff_remission_texture), PCL_SMAC_KNOB(stuff_remission_texture_scale),
    PCL_SMAC_KNOB(stuff_remission_speckle), PCL_SMAC_KNOB(foliage_remission_speckle),
    PCL_SMAC_KNOB(grass_remission_speckle), PCL_SMAC_KNOB(facade_remission_speckle),
    PCL_SMAC_KNOB(fence_remission_speckle), PCL_SMAC_KNOB(bark_remission_speckle),
    PCL_SMAC_KNOB(pole_remission_speckle), PCL_SMAC_KNOB(sidewalk_remission_speckle),
    PCL_SMAC_KNOB(parking_remission_speckle), PCL_SMAC_KNOB(vehicle_remission_speckle),
    PCL_SMAC_KNOB(cycle_remission_speckle), PCL_SMAC_KNOB(person_remission_speckle),
    PCL_SMAC_KNOB(remission_speckle_scale),
};
#undef PCL_SMAC_KNOB
constexpr SwitchKnob kSwitchKnobs[] = {{"backdrop", &SceneParams::backdrop}, {"facade_relief", &SceneParams::facade_relief}};

bool isKnob(const std::string& key) {
  for (const NumberKnob& k : kNumberKnobs)
    if (key == k.name) return true;
  for (const SwitchKnob& k : kSwitchKnobs)
    if (key == k.name) return true;
  return false;
}

}  // namespace

SceneParams SceneParams::load(const std::string& path) {
  const YAML::Node doc = detail::loadYaml(readWholeFile(path, "scene file"), path);
  if (doc.IsNull()) return SceneParams();  // empty or comments only: every knob at its default
  if (!doc.IsMap()) throw fileError(path, "scene file is not a YAML mapping");
  const detail::YamlMap root(doc, "", path);  // keys checked; lookups never throw
  for (const auto& e : root.entries())
    if (!isKnob(e.name)) throw fileError(path, "unknown scene knob '" + e.name + "'");
  SceneParams p;
  for (const NumberKnob& k : kNumberKnobs) root.read(k.name, p.*k.field);
  for (const SwitchKnob& k : kSwitchKnobs) root.read(k.name, p.*k.field);
  try {
    p.validate();
  } catch (const Error& e) {
    throw fileError(path, e.what());
  }
  return p;
}

void writeSceneFile(const std::string& path, const SceneParams& params, const std::vector<std::string>& header) {
  params.validate();
  std::ostringstream o;
  o << std::setprecision(17);
  for (const std::string& line : header) o << "# " << line << "\n";
  for (const NumberKnob& k : kNumberKnobs) o << k.name << ": " << params.*k.field << "\n";
  for (const SwitchKnob& k : kSwitchKnobs) o << k.name << ": " << (params.*k.field ? "true" : "false") << "\n";
  const std::string text = o.str();
  writeFileAtomic(path, text.data(), text.size());
}

}  // namespace pcl_smac::sim
