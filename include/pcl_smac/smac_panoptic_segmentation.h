#pragma once
/// \file smac_panoptic_segmentation.h
/// pcl::SMACPanopticSegmentation: SMAC-Seg LiDAR panoptic segmentation as a PCL class.
/// Input: a cloud (PointXYZI by default; any XYZ type with PCL_NO_PRECOMPILE, intensity
/// used when the type has it). Output: a PointXYZL cloud with one point per input point
/// (or per index), in the same order, xyz and header copied, and
/// label = raw SemanticKITTI semantic id | instance id << 16, the encoding of .label files.
/// See docs/pcl_facade.md.
///
/// \code
///   pcl::SMACPanopticSegmentation<pcl::PointXYZI> seg;   // the shipped model by default
///   seg.setInputCloud(cloud);
///   pcl::PointCloud<pcl::PointXYZL> labels;
///   seg.segment(labels);
/// \endcode

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <pcl/PointIndices.h>
#include <pcl/pcl_base.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/pipeline/panoptic_pipeline.h"
#include "pcl_smac/core/pipeline/semantic_backend.h"
#include "pcl_smac/core/range/sensor.h"

namespace pcl {

template <typename PointT = pcl::PointXYZI, typename PointLT = pcl::PointXYZL>
class SMACPanopticSegmentation : public PCLBase<PointT> {
  using BaseClass = PCLBase<PointT>;

 public:
  using PointCloud = pcl::PointCloud<PointT>;
  using PointCloudConstPtr = typename PointCloud::ConstPtr;
  using PointCloudL = pcl::PointCloud<PointLT>;
  using Ptr = shared_ptr<SMACPanopticSegmentation<PointT, PointLT>>;
  using ConstPtr = shared_ptr<const SMACPanopticSegmentation<PointT, PointLT>>;
  using BackendPtr = std::shared_ptr<pcl_smac::SemanticBackend>;

  using BaseClass::setIndices;
  using BaseClass::setInputCloud;

  /// Needs no model file: the model is found and loaded at the first segment().
  SMACPanopticSegmentation() = default;
  ~SMACPanopticSegmentation() override = default;

  /// Model file to load (a .smac file). Default: "" = the shipped model (see
  /// pcl_smac::defaultModelPath()). Replaces a backend set with setSemanticBackend().
  void setModelFile(const std::string& path) { model_file_ = path; backend_.reset(); invalidate(); }
  const std::string& getModelFile() const { return model_file_; }

  /// Uses this backend instead of a model file (another network, or
  /// pcl_smac::GroundTruthOracleBackend). Default: none (the model file is loaded).
  void setSemanticBackend(const BackendPtr& backend) { backend_ = backend; invalidate(); }
  /// The backend in use (null before the first segment() unless one was set).
  BackendPtr getSemanticBackend() const { return backend_; }

  /// Projection sensor. Default: the model's own sensor (HDL-64E for the shipped model).
  void setSensor(const pcl_smac::SensorParams& sensor) { sensor_ = sensor; has_sensor_ = true; invalidate(); }
  /// Sensor by preset name (hdl64, hdl32, vlp16, os1-128) or YAML file; false (and
  /// PCL_ERROR) when unknown.
  bool setSensor(const std::string& preset_or_file);
  /// The sensor set with setSensor(), else the backend's once known, else HDL-64E.
  pcl_smac::SensorParams getSensor() const;

  /// BEV cell side in metres. Default 0.5 (paper).
  void setCellSize(float size) { params_.instance.sma.cell_size = size; invalidate(); }
  float getCellSize() const { return static_cast<float>(params_.instance.sma.cell_size); }
  /// One SMA kernel size K for every class (clears the per-class kernels). Default 7
  /// (paper), except the classes of getKernelSizeByClass().
  void setKernelSize(int k) {
    params_.instance.sma.kernel_size = k;
    params_.instance.sma_kernel_by_class.clear();
    invalidate();
  }
  int getKernelSize() const { return params_.instance.sma.kernel_size; }
  /// SMA kernel size per thing class by name (0 = no attention: the class's cells keep
  /// their mean shifted position); the classes not listed use getKernelSize(). Default:
  /// InstanceParams::defaultSmaKernelByClass() (bicycle 0). An unknown name makes
  /// segment() fail naming it.
  void setKernelSizeByClass(const std::map<std::string, int>& kernels) {
    params_.instance.sma_kernel_by_class = kernels;
    invalidate();
  }
  const std::map<std::string, int>& getKernelSizeByClass() const { return params_.instance.sma_kernel_by_class; }
  /// One BFS radius r in metres for every class (clears the per-class radii). Without a
  /// call, each thing class has its own (getBfsRadiusByClass()); 0.75 for any other.
  void setBfsRadius(float r) {
    params_.instance.bfs_radius = r;
    params_.instance.bfs_radius_by_class.clear();
    invalidate();
  }
  float getBfsRadius() const { return params_.instance.bfs_radius; }
  /// BFS radius per thing class by name (e.g. {{"car", 1.0f}, {"person", 0.3f}}); the
  /// classes not listed use getBfsRadius(). Default: InstanceParams::defaultBfsRadiusByClass().
  /// An unknown name makes segment() fail naming it.
  void setBfsRadiusByClass(const std::map<std::string, float>& radii) {
    params_.instance.bfs_radius_by_class = radii;
    invalidate();
  }
  const std::map<std::string, float>& getBfsRadiusByClass() const { return params_.instance.bfs_radius_by_class; }
  /// Most occupied BEV cells a scan may produce (smac / bfs backends); segment() fails
  /// with PCL_ERROR naming both counts beyond it. Default 2^20; 0 = no limit.
  void setMaxBevCells(std::size_t n) { params_.instance.max_bev_cells = n; invalidate(); }
  std::size_t getMaxBevCells() const { return params_.instance.max_bev_cells; }
  /// Instance backend: "smac" (default), "bfs", "hdbscan", "meanshift" or "euclidean".
  void setInstanceBackend(const std::string& name) { params_.instance.backend = name; invalidate(); }
  const std::string& getInstanceBackend() const { return params_.instance.backend; }
  /// Instances with fewer points get instance id 0. Default 5.
  void setMinPointsPerInstance(std::size_t n) { params_.min_points_per_instance = n; invalidate(); }
  std::size_t getMinPointsPerInstance() const { return params_.min_points_per_instance; }
  /// KNN label transfer to every point (default true, k 5, window 5, sigma 1, cutoff 1 m);
  /// false = every point takes its pixel's label.
  void setUseKnn(bool use) { params_.use_knn = use; invalidate(); }
  bool getUseKnn() const { return params_.use_knn; }
  void setKnnParameters(const pcl_smac::KnnParams& knn) { params_.knn = knn; invalidate(); }
  const pcl_smac::KnnParams& getKnnParameters() const { return params_.knn; }
  /// Every parameter at once (also HDBSCAN, mean shift, Euclidean settings); see
  /// pcl_smac::PanopticParams (fillable from YAML with PanopticParams::load).
  void setParameters(const pcl_smac::PanopticParams& params) { params_ = params; invalidate(); }
  const pcl_smac::PanopticParams& getParameters() const { return params_; }

  /// Threads for the network and the KNN vote; 0 (default) = every core the process may run
  /// on (its CPU affinity).
  void setNumberOfThreads(unsigned int nr_threads = 0) { threads_ = nr_threads; }
  unsigned int getNumberOfThreads() const { return threads_; }

  /// Segments the input (or its indices) into `output`: one labelled point per input
  /// point / index, in order. NaN points get label 0. On error (no input, no model)
  /// PCL_ERROR and an empty output.
  void segment(PointCloudL& output);
  /// As segment(output), and one PointIndices per instance (indices into the input cloud,
  /// instance k at position k - 1).
  void segment(PointCloudL& output, std::vector<pcl::PointIndices>& instances);
  /// The same as segment(output), for code written against PCL filters.
  void filter(PointCloudL& output) { segment(output); }

  /// Stage timings and counts of the last successful segment().
  const pcl_smac::PanopticResult& getLastResult() const { return last_; }

 protected:
  using BaseClass::deinitCompute;
  using BaseClass::fake_indices_;
  using BaseClass::indices_;
  using BaseClass::initCompute;
  using BaseClass::input_;

  /// Loads the model and builds the pipeline when needed; false (with PCL_ERROR) on failure.
  bool preparePipeline();
  void invalidate() { pipeline_.reset(); }

  std::string model_file_;
  BackendPtr backend_;
  pcl_smac::SensorParams sensor_ = pcl_smac::SensorParams::hdl64();
  bool has_sensor_ = false;
  pcl_smac::PanopticParams params_;
  unsigned int threads_ = 0;
  std::shared_ptr<pcl_smac::PanopticPipeline> pipeline_;
  pcl_smac::PanopticResult last_;
};

}  // namespace pcl

#ifdef PCL_NO_PRECOMPILE
#include "pcl_smac/impl/smac_panoptic_segmentation.hpp"
#endif
