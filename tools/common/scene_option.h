#pragma once
/// \file scene_option.h
/// The --scene option of the tools that simulate scans (the simulator's scene knobs).

#include <string>

#include <boost/program_options/options_description.hpp>
#include <boost/program_options/value_semantic.hpp>

#include "pcl_smac/sim/scene.h"

namespace pcl_smac::tools {

/// Adds `--scene FILE` to `opts`, bound to `path`.
inline void addSceneOption(boost::program_options::options_description& opts, std::string& path) {
  opts.add_options()("scene", boost::program_options::value(&path),
                     "simulator scene file (YAML: scene knobs by name, see docs/simulator.md; default: the built-in scenes)");
}

/// The scene knobs of a --scene file, the defaults when `path` is empty. Throws
/// pcl_smac::Error naming the file (see SceneParams::load).
inline sim::SceneParams sceneFromOption(const std::string& path) {
  return path.empty() ? sim::SceneParams() : sim::SceneParams::load(path);
}

}  // namespace pcl_smac::tools
