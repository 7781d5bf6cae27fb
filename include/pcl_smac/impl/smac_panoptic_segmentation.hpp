#pragma once
/// \file impl/smac_panoptic_segmentation.hpp
/// Bodies of pcl::SMACPanopticSegmentation (see smac_panoptic_segmentation.h).

#include <cmath>
#include <exception>
#include <thread>

#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/type_traits.h>

#include "pcl_smac/core/error.h"
#include "pcl_smac/facade_support.h"
#include "pcl_smac/smac_panoptic_segmentation.h"

namespace pcl {

template <typename PointT, typename PointLT>
bool SMACPanopticSegmentation<PointT, PointLT>::setSensor(const std::string& preset_or_file) {
  try {
    setSensor(pcl_smac::SensorParams::fromNameOrFile(preset_or_file));
    return true;
  } catch (const std::exception& e) {
    PCL_ERROR("[pcl::SMACPanopticSegmentation::setSensor] %s\n", e.what());
    return false;
  }
}

template <typename PointT, typename PointLT>
pcl_smac::SensorParams SMACPanopticSegmentation<PointT, PointLT>::getSensor() const {
  if (has_sensor_) return sensor_;
  if (backend_) return backend_->sensor();
  return pcl_smac::SensorParams::hdl64();
}

template <typename PointT, typename PointLT>
bool SMACPanopticSegmentation<PointT, PointLT>::preparePipeline() {
  if (pipeline_) return true;
  try {
    if (!backend_) {
      const std::string path = model_file_.empty() ? pcl_smac::defaultModelPath() : model_file_;
      if (path.empty()) {
        PCL_ERROR("[pcl::SMACPanopticSegmentation::segment] No model set and no shipped model found in "
                  "<data>/models (call setModelFile() or setSemanticBackend())\n");
        return false;
      }
      backend_ = pcl_smac::loadModelBackend(path);
    }
    pipeline_ = std::make_shared<pcl_smac::PanopticPipeline>(backend_, pcl_smac::ClassConfig::loadDefault(), params_,
                                                             has_sensor_ ? sensor_ : backend_->sensor());
    return true;
  } catch (const std::exception& e) {
    PCL_ERROR("[pcl::SMACPanopticSegmentation::segment] %s\n", e.what());
    return false;
  }
}

template <typename PointT, typename PointLT>
void SMACPanopticSegmentation<PointT, PointLT>::segment(PointCloudL& output) {
  std::vector<pcl::PointIndices> instances;
  segment(output, instances);
}

template <typename PointT, typename PointLT>
void SMACPanopticSegmentation<PointT, PointLT>::segment(PointCloudL& output,
                                                        std::vector<pcl::PointIndices>& instances) {
  output.clear();
  instances.clear();
  if (!initCompute()) return;
  output.header = input_->header;
  const std::size_t n = indices_->size();
  if (n == 0) {
    output.width = 0;
    output.height = 1;
    output.is_dense = true;
    deinitCompute();
    return;
  }
  if (!preparePipeline()) {
    deinitCompute();
    return;
  }
  // The indexed points as PointXYZI, the pipeline's input (intensity 0 when the type has none).
  pcl_smac::Cloud cloud;
  cloud.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const PointT& p = (*input_)[(*indices_)[i]];
    pcl::PointXYZI& q = cloud[i];
    q.x = p.x;
    q.y = p.y;
    q.z = p.z;
    if constexpr (pcl::traits::has_intensity_v<PointT>) q.intensity = p.intensity;
    else q.intensity = 0.0f;
  }
  try {
    pipeline_->setNumberOfThreads(static_cast<int>(threads_));
    last_ = pipeline_->segment(cloud);
  } catch (const std::exception& e) {
    PCL_ERROR("[pcl::SMACPanopticSegmentation::segment] %s\n", e.what());
    deinitCompute();
    return;
  }
  output.resize(n);
  bool dense = true;
  for (std::size_t i = 0; i < n; ++i) {
    const PointT& p = (*input_)[(*indices_)[i]];
    PointLT& q = output[i];
    q.x = p.x;
    q.y = p.y;
    q.z = p.z;
    const bool finite = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
    q.label = finite ? last_.labels[i] : 0u;
    dense = dense && finite;
  }
  // An organised input segmented whole stays organised; an index subset is a list.
  if (fake_indices_ && input_->height > 1) {
    output.width = input_->width;
    output.height = input_->height;
  } else {
    output.width = static_cast<std::uint32_t>(n);
    output.height = 1;
  }
  output.is_dense = dense;
  instances.resize(last_.instance_count);
  for (auto& ind : instances) ind.header = input_->header;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t id = pcl_smac::instanceOf(output[i].label);
    if (id > 0 && id <= instances.size()) instances[id - 1].indices.push_back((*indices_)[i]);
  }
  deinitCompute();
}

}  // namespace pcl

#define PCL_INSTANTIATE_SMACPanopticSegmentation(T) template class pcl::SMACPanopticSegmentation<T, pcl::PointXYZL>;
