#pragma once
// Internal to bags/: placing a decoded sample in the fixed frame by tf2::BufferCore, shared by the
// readers of every bag format (ROS 2's transforms go into the same ROS 1 tf2 buffer).
#include <geometry_msgs/Transform.h>
#include <ros/time.h>
#include <tf2/buffer_core.h>

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "cairn/bags/bag.h"
#include "cairn/bags/range.h"

namespace cairn::bags::detail {

Eigen::Isometry3d ToEigen(const geometry_msgs::Transform& t);

/// The buffer's cache for bags spanning `seconds`: every transform is kept.
ros::Duration CacheFor(double seconds);

/// --fixed-frame, else "map" if the TF tree has it, else "odom"; *reason says which and why.
std::string ChooseFixedFrame(const BagOptions& options, const tf2::BufferCore& tf, std::string* reason);

/// X_WS at `stamp`, or why not (never extrapolated; BagOptions::tf_tolerance past the newest).
Result<Eigen::Isometry3d> Lookup(const tf2::BufferCore& tf, const std::string& W, const std::string& S,
                                 const ros::Time& stamp, double tolerance);

/// tf2's setTransform, refusing what it would throw on (a stamp whose cache window leaves ROS
/// time's range: found by fuzzing) as well as what it refuses itself; true if loaded.
bool SetTransform(tf2::BufferCore* tf, const geometry_msgs::TransformStamped& t, bool is_static);

/// A ROS 2 stamp as ROS 1 time, if it is one (0 <= sec, nanosec < 1e9).
bool StampOf(int32_t sec, uint32_t nanosec, ros::Time* stamp);

/// A sample's header as placement needs it: a stamp (tf2 reads 0 as "the newest transform") and a
/// frame (a leading '/', ROS 1's, is dropped).
Status CheckHeader(const ros::Time& stamp, std::string* frame);

/// Places one sample (points in its frame S, or a Range cone along S's +x axis) in W and hands it
/// to `sink`; a sample that cannot be placed is counted in r->skipped with its reason.
/// Points whose z in W lies outside [options.min_z, options.max_z] are dropped and counted.
Status Place(const tf2::BufferCore& tf, const std::string& W, const BagOptions& options, const std::string& topic,
             const std::string& S, const ros::Time& stamp, const std::vector<Eigen::Vector3d>& p_S,
             double max_range, TopicReport* r, const ScanSink& sink, const DecodedRange* cone = nullptr);
/// The options' own checks (tf_tolerance, the z band): "" or why not.
std::string CheckOptions(const BagOptions& options);

}  // namespace cairn::bags::detail
