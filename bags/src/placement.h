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

namespace cairn::bags::detail {

Eigen::Isometry3d ToEigen(const geometry_msgs::Transform& t);

/// The buffer's cache for bags spanning `seconds`: every transform is kept.
ros::Duration CacheFor(double seconds);

/// --fixed-frame, else "map" if the TF tree has it, else "odom"; *reason says which and why.
std::string ChooseFixedFrame(const BagOptions& options, const tf2::BufferCore& tf, std::string* reason);

/// X_WS at `stamp`, or why not (never extrapolated; BagOptions::tf_tolerance past the newest).
Result<Eigen::Isometry3d> Lookup(const tf2::BufferCore& tf, const std::string& W, const std::string& S,
                                 const ros::Time& stamp, double tolerance);

/// A sample's header as placement needs it: a stamp (tf2 reads 0 as "the newest transform") and a
/// frame (a leading '/', ROS 1's, is dropped).
Status CheckHeader(const ros::Time& stamp, std::string* frame);

/// Places one sample (points in its frame S) in W and hands it to `sink`; a sample that cannot be
/// placed is counted in r->skipped with its reason.
Status Place(const tf2::BufferCore& tf, const std::string& W, double tolerance, const std::string& topic,
             const std::string& S, const ros::Time& stamp, const std::vector<Eigen::Vector3d>& p_S,
             double max_range, TopicReport* r, const ScanSink& sink);

}  // namespace cairn::bags::detail
