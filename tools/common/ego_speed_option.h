#pragma once
/// \file ego_speed_option.h
/// The --ego-speed-max option of the tools that simulate scans (the top speed of the ego
/// vehicle; each simulated scan draws its speed in [ego_speed_min, this]).

#include <string>

#include <boost/program_options/options_description.hpp>
#include <boost/program_options/value_semantic.hpp>

#include "pcl_smac/sim/simulator.h"
#include "tool_main.h"

namespace pcl_smac::tools {

/// Adds `--ego-speed-max V` to `opts`, bound to `value` (default: the simulator's).
inline void addEgoSpeedOption(boost::program_options::options_description& opts, double& value) {
  value = sim::SimulatorParams{}.ego_speed_max;
  opts.add_options()("ego-speed-max", boost::program_options::value(&value)->default_value(value),
                     "top ego speed of the simulated scans, m/s (each scan draws one in [0, this]; deskewed like SemanticKITTI's)");
}

/// Sets `params.ego_speed_max` to `value`; returns whether it differs from the default.
/// Throws UsageError when `value` is outside [ego_speed_min, 60].
inline bool applyEgoSpeedOption(sim::SimulatorParams& params, double value) {
  if (!(value >= params.ego_speed_min && value <= 60.0))
    throw UsageError{"--ego-speed-max must be in [" + std::to_string(params.ego_speed_min) + ", 60] m/s"};
  const bool changed = value != sim::SimulatorParams{}.ego_speed_max;
  params.ego_speed_max = value;
  return changed;
}

}  // namespace pcl_smac::tools
