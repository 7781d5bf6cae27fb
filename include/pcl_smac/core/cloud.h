#pragma once
/// \file cloud.h
/// The library's point cloud types: a scan is PointXYZI (intensity holds the remission), a
/// labelled cloud PointXYZL (label = semantic id | instance << 16, as SemanticKITTI).

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace pcl_smac {

using Cloud = pcl::PointCloud<pcl::PointXYZI>;
using LabelCloud = pcl::PointCloud<pcl::PointXYZL>;

}  // namespace pcl_smac
