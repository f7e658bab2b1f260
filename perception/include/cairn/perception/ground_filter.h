#pragma once
// octomap_server's ground-plane filter (filter_ground_plane, OctomapServer::filterGroundPlane),
// done by PCL's plane segmentation (pcl::SACSegmentation, RANSAC on a plane perpendicular to z)
// in one translation unit. Ground points then only clear the rays to them: a robot's own floor
// is not an obstacle, and a cloud's floor points still tell which space is free.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "cairn/common/result.h"

namespace cairn::perception {

/// octomap_server's ground_filter.* parameters, with its defaults.
struct GroundFilterOptions {
  double distance = 0.04;        // [m] ground_filter.distance: RANSAC inlier distance to the plane
  double angle = 0.15;           // [rad] ground_filter.angle: the plane's normal within this of z
  double plane_distance = 0.07;  // [m] ground_filter.plane_distance: a plane within this of the
                                 // base frame's origin is the ground; others are obstacles
};

/// Ok if the options are usable, otherwise why not (full-precision values).
Status ValidateGroundFilter(const GroundFilterOptions& options);

/// Which points of a cloud in the robot's base frame B (z up, origin on the ground) are ground, as
/// octomap_server decides: clouds of fewer than 50 points have no ground. Otherwise horizontal
/// planes are segmented one after the other (RANSAC, at most 200 iterations, coefficients
/// optimised) while more than 10 points remain; the first plane whose distance from B's origin is
/// below plane_distance is the ground, and planes before it are obstacles. When none is, the points
/// with |z| <= plane_distance are the ground. PCL's RANSAC is seeded (12345): the same cloud
/// always splits the same way, so a live map and a rebuild of its log agree. A cloud of more than
/// 2,000,000 points is refused (the work is 200 passes over it).
Result<std::vector<bool>> GroundPoints(const std::vector<Eigen::Vector3d>& p_B, const GroundFilterOptions& options);

}  // namespace cairn::perception
