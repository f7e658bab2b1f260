#pragma once
// Point-cloud clean-up before map insertion, done by PCL (pcl::VoxelGrid and
// pcl::StatisticalOutlierRemoval) in one translation unit, so no PCL header leaks out of here.
// Stereo clouds are sparse but noisy at depth discontinuities (2D/2 matches edges), which is what
// the outlier filter is for; the voxel filter thins dense clouds to about one point per voxel.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "cairn/common/result.h"

namespace cairn::perception {

struct PointCloudFilterOptions {
  /// Voxel-grid leaf size [m]; 0 = no voxel filter. Each occupied voxel is replaced by the
  /// centroid of its points (PCL VoxelGrid).
  double voxel_leaf = 0.0;
  /// Statistical outlier removal: a point is dropped when its mean distance to its `outlier_k`
  /// nearest neighbours exceeds mean + outlier_stddev * stddev over the cloud; 0 = off.
  int outlier_k = 0;
  double outlier_stddev = 1.0;
};

/// Ok if the options are usable, otherwise why not (full-precision values).
Status ValidateFilterOptions(const PointCloudFilterOptions& options);

struct FilterStats {
  size_t input = 0, after_voxel = 0, after_outliers = 0;
};

/// Applies the voxel filter, then outlier removal. Rejects non-finite points and a leaf so small
/// that PCL's voxel indices would overflow (PCL would warn and silently skip the filter).
Status FilterPointCloud(const std::vector<Eigen::Vector3d>& points,
                        const PointCloudFilterOptions& options,
                        std::vector<Eigen::Vector3d>* out, FilterStats* stats = nullptr);

}  // namespace cairn::perception
