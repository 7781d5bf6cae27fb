#pragma once
// A tiny random model for the network tests: base width 4, the default class count, a coarse
// 16 x 128 HDL-64E-like image, weights drawn after torch::manual_seed(seed).
#include <cstdint>

#include <torch/torch.h>

#include "pcl_smac/core/class_config.h"
#include "pcl_smac/net/model_io.h"

namespace pcl_smac_test {

inline pcl_smac::net::LoadedModel tinyModel(
    pcl_smac::net::ModelInfo::RemissionInput input = pcl_smac::net::ModelInfo::RemissionInput::kPerPixel,
    std::uint64_t seed = 3) {
  pcl_smac::net::LoadedModel m;
  m.info.config.base_width = 4;
  m.info.config.num_classes = pcl_smac::ClassConfig::loadDefault().numClasses();
  m.info.sensor.height = 16;
  m.info.sensor.width = 128;
  m.info.remission_input = input;
  torch::manual_seed(seed);
  m.net = pcl_smac::net::SmacNet(m.info.config);
  return m;
}

}  // namespace pcl_smac_test
