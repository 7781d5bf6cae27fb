// Precompiled pcl::SMACPanopticSegmentation for PointXYZI and PointXYZ (other point types
// through PCL_NO_PRECOMPILE and the template in impl/).
#include <pcl/impl/instantiate.hpp>
#include <pcl/point_types.h>

#include "pcl_smac/impl/smac_panoptic_segmentation.hpp"
#include "pcl_smac/smac_panoptic_segmentation.h"

#define PCL_SMAC_FACADE_TYPES (pcl::PointXYZI)(pcl::PointXYZ)
PCL_INSTANTIATE(SMACPanopticSegmentation, PCL_SMAC_FACADE_TYPES)
