// The only translation unit that includes PCL.
#include "cairn/perception/point_cloud_filters.h"

#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>

#include "cairn/geometry/polygon.h"  // FullPrecision

namespace cairn::perception {

Status ValidateFilterOptions(const PointCloudFilterOptions& o) {
  if (!(std::isfinite(o.voxel_leaf) && o.voxel_leaf >= 0))
    return Error{"voxel_leaf must be finite and >= 0, got " + geometry::FullPrecision(o.voxel_leaf)};
  if (o.outlier_k < 0 || o.outlier_k > 1000)
    return Error{"outlier_k must lie in [0, 1000], got " + std::to_string(o.outlier_k)};
  if (!(std::isfinite(o.outlier_stddev) && o.outlier_stddev >= 0))
    return Error{"outlier_stddev must be finite and >= 0, got " + geometry::FullPrecision(o.outlier_stddev)};
  return Status();
}

Status FilterPointCloud(const std::vector<Eigen::Vector3d>& points,
                        const PointCloudFilterOptions& options,
                        std::vector<Eigen::Vector3d>* out, FilterStats* stats) {
  CAIRN_RETURN_IF_ERROR(ValidateFilterOptions(options));
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) return Error{"point " + std::to_string(i) + " is not finite"};
    lo = lo.cwiseMin(points[i]);
    hi = hi.cwiseMax(points[i]);
  }
  if (options.voxel_leaf > 0 && !points.empty()) {
    // pcl::VoxelGrid indexes voxels with one 32-bit integer.
    const Eigen::Vector3d cells = ((hi - lo) / options.voxel_leaf).array().floor() + 1.0;
    if (cells.prod() > 2147483647.0)
      return Error{"voxel_leaf " + geometry::FullPrecision(options.voxel_leaf) + " is too small for a cloud spanning " +
             geometry::FullPrecision((hi - lo).maxCoeff()) + " m (more than 2^31 voxels)"};
  }
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->reserve(points.size());
  for (const auto& p : points) cloud->push_back(pcl::PointXYZ(float(p.x()), float(p.y()), float(p.z())));
  FilterStats s;
  s.input = points.size();
  if (options.voxel_leaf > 0 && !cloud->empty()) {
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setInputCloud(cloud);
    const float leaf = static_cast<float>(options.voxel_leaf);
    grid.setLeafSize(leaf, leaf, leaf);
    auto thinned = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    grid.filter(*thinned);
    cloud = thinned;
  }
  s.after_voxel = cloud->size();
  // SOR needs k neighbours besides the point itself.
  if (options.outlier_k > 0 && cloud->size() > static_cast<size_t>(options.outlier_k)) {
    pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
    sor.setInputCloud(cloud);
    sor.setMeanK(options.outlier_k);
    sor.setStddevMulThresh(options.outlier_stddev);
    auto kept = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    sor.filter(*kept);
    cloud = kept;
  }
  s.after_outliers = cloud->size();
  out->clear();
  out->reserve(cloud->size());
  for (const auto& p : *cloud) out->emplace_back(p.x, p.y, p.z);
  if (stats) *stats = s;
  return Status();
}

}  // namespace cairn::perception
