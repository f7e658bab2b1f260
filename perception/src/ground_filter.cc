// The ground-plane filter's translation unit: PCL's segmentation stays behind ground_filter.h.
#include "cairn/perception/ground_filter.h"

#include <pcl/ModelCoefficients.h>
#include <pcl/console/print.h>
#include <pcl/PointIndices.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <cmath>
#include <numeric>

#include "cairn/geometry/polygon.h"  // FullPrecision

namespace cairn::perception {

Status ValidateGroundFilter(const GroundFilterOptions& o) {
  if (!(std::isfinite(o.distance) && o.distance > 0))
    return Error{"ground_filter.distance must be finite and > 0, got " + geometry::FullPrecision(o.distance)};
  if (!(std::isfinite(o.angle) && o.angle >= 0 && o.angle < M_PI / 2))
    return Error{"ground_filter.angle must lie in [0, pi/2) rad, got " + geometry::FullPrecision(o.angle)};
  if (!(std::isfinite(o.plane_distance) && o.plane_distance >= 0))
    return Error{"ground_filter.plane_distance must be finite and >= 0, got " + geometry::FullPrecision(o.plane_distance)};
  return Status();
}

namespace {

// octomap_server's thresholds (filterGroundPlane): no segmentation of a cloud under 50 points,
// none of a remainder of 10 or fewer, 200 RANSAC iterations.
constexpr size_t kMinCloud = 50, kMinRemainder = 10;
constexpr int kIterations = 200;
// Each iteration tests every point: a bound on one cloud's work (a hostile cloud of 10 million
// points, the sample limit, would hold the map's writer for seconds). A real lidar's cloud is
// under 300,000 points.
constexpr size_t kMaxCloud = 2000000;

// The ground when no plane is: points within plane_distance of B's xy plane (octomap_server's
// "rough filtering on height").
std::vector<bool> ByHeight(const std::vector<Eigen::Vector3d>& p_B, double plane_distance) {
  std::vector<bool> ground(p_B.size());
  for (size_t i = 0; i < p_B.size(); ++i) ground[i] = std::abs(p_B[i].z()) <= plane_distance;
  return ground;
}

}  // namespace

Result<std::vector<bool>> GroundPoints(const std::vector<Eigen::Vector3d>& p_B, const GroundFilterOptions& o) {
  CAIRN_RETURN_IF_ERROR(ValidateGroundFilter(o));
  if (p_B.size() > kMaxCloud)
    return Error{"more than " + std::to_string(kMaxCloud) + " points in one cloud (" + std::to_string(p_B.size()) + ")"};
  for (size_t i = 0; i < p_B.size(); ++i)
    if (!p_B[i].allFinite()) return Error{"point " + std::to_string(i) + " is not finite"};
  std::vector<bool> ground(p_B.size(), false);
  if (p_B.size() < kMinCloud) return ground;
  // "No plane found" is an outcome here, which PCL would print to the console as an error.
  static const bool quiet = (pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS), true);
  static_cast<void>(quiet);
  pcl::SACSegmentation<pcl::PointXYZ> seg;  // not random: seeded 12345 at every segment()
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_PERPENDICULAR_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setMaxIterations(kIterations);
  seg.setDistanceThreshold(o.distance);
  seg.setAxis(Eigen::Vector3f::UnitZ());
  seg.setEpsAngle(o.angle);
  // The points not yet assigned to a plane, and where each sits in p_B.
  auto rest = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  std::vector<size_t> index(p_B.size());
  std::iota(index.begin(), index.end(), size_t{0});
  rest->reserve(p_B.size());
  for (const auto& p : p_B) rest->push_back(pcl::PointXYZ(float(p.x()), float(p.y()), float(p.z())));
  while (rest->size() > kMinRemainder) {
    pcl::PointIndices inliers;
    pcl::ModelCoefficients plane;
    seg.setInputCloud(rest);
    seg.segment(inliers, plane);
    if (inliers.indices.empty() || plane.values.size() != 4) break;  // no plane
    const bool is_ground = std::abs(plane.values[3]) < o.plane_distance;
    std::vector<bool> in_plane(rest->size(), false);
    for (int k : inliers.indices) in_plane[static_cast<size_t>(k)] = true;
    auto next = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    std::vector<size_t> next_index;
    for (size_t k = 0; k < rest->size(); ++k) {
      if (in_plane[k]) {
        ground[index[k]] = is_ground;  // a plane that is not the ground is an obstacle
      } else {
        next->push_back((*rest)[k]);
        next_index.push_back(index[k]);
      }
    }
    if (is_ground) return ground;  // the rest are obstacles
    rest = std::move(next);
    index = std::move(next_index);
  }
  return ByHeight(p_B, o.plane_distance);
}

}  // namespace cairn::perception
