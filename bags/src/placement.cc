#include "placement.h"

#include <tf2/exceptions.h>

#include <algorithm>
#include <cmath>

#include "cairn/geometry/polygon.h"  // FullPrecision

namespace cairn::bags::detail {

Eigen::Isometry3d ToEigen(const geometry_msgs::Transform& t) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(t.translation.x, t.translation.y, t.translation.z);
  X.linear() = Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z).normalized().toRotationMatrix();
  return X;
}

ros::Duration CacheFor(double seconds) { return ros::Duration(std::min(std::max(seconds, 0.0) + 60.0, 2.0e9)); }

std::string ChooseFixedFrame(const BagOptions& options, const tf2::BufferCore& tf, std::string* reason) {
  if (!options.fixed_frame.empty()) {
    *reason = "--fixed-frame";
    return options.fixed_frame;
  }
  if (tf._frameExists("map")) {
    *reason = "the TF tree has 'map'";
    return "map";
  }
  *reason = "the TF tree has no 'map'";
  return "odom";
}

// X_WS at `stamp`, or why not.
Result<Eigen::Isometry3d> Lookup(const tf2::BufferCore& tf, const std::string& W, const std::string& S,
                                 const ros::Time& stamp, double tolerance) {
  try {
    return ToEigen(tf.lookupTransform(W, S, stamp).transform);
  } catch (const tf2::ExtrapolationException&) {
    // Past the newest transform by at most the tolerance: that transform (never extrapolated).
    if (tolerance > 0) {
      try {
        const auto newest = tf.lookupTransform(W, S, ros::Time(0));
        const double ahead = (stamp - newest.header.stamp).toSec();
        if (ahead > 0 && ahead <= tolerance) return ToEigen(newest.transform);
      } catch (const tf2::TransformException&) {
      }
    }
    return Error{"stamp outside the transforms " + W + " <- " + S};
  } catch (const tf2::LookupException&) {
    return Error{"no transform " + W + " <- " + S + " (frame unknown)"};
  } catch (const tf2::ConnectivityException&) {
    return Error{"no transform " + W + " <- " + S + " (frames not connected)"};
  } catch (const tf2::TransformException&) {
    return Error{"no transform " + W + " <- " + S};
  } catch (const std::exception& e) {  // ros::Time's range (a hostile stamp)
    return Error{std::string("no transform at this stamp: ") + e.what()};
  }
}

bool SetTransform(tf2::BufferCore* tf, const geometry_msgs::TransformStamped& t, bool is_static) {
  // Not 0 unless static (tf2 would read it as "the newest"). tf2 adds its cache span to stamps:
  // near the end of ROS time's range ros::Time throws (found by fuzzing), refused here.
  if (!is_static && t.header.stamp.isZero()) return false;
  try {
    return tf->setTransform(t, "bag", is_static);
  } catch (const std::exception&) {
    return false;
  }
}

bool StampOf(int32_t sec, uint32_t nanosec, ros::Time* stamp) {
  if (sec < 0 || nanosec >= 1000000000u) return false;
  *stamp = ros::Time(static_cast<uint32_t>(sec), nanosec);
  return true;
}

Status CheckHeader(const ros::Time& stamp, std::string* frame) {
  if (stamp.isZero()) return Error{"header.stamp is 0"};
  if (frame->empty()) return Error{"header.frame_id is empty"};
  if ((*frame)[0] == '/') frame->erase(0, 1);
  return Status();
}

std::string CheckOptions(const BagOptions& o) {
  if (!(o.tf_tolerance >= 0 && o.tf_tolerance <= 3600))
    return "--tf-tolerance must be in [0, 3600] s, got " + geometry::FullPrecision(o.tf_tolerance);
  if (std::isnan(o.min_z) || std::isnan(o.max_z) || !(o.min_z < o.max_z))
    return "--pointcloud-min-z must be below --pointcloud-max-z, got " + geometry::FullPrecision(o.min_z) + " and " +
           geometry::FullPrecision(o.max_z);
  return CheckGroundFilter(o.filter_ground, o.base_frame, o.ground);
}

}  // namespace cairn::bags::detail

namespace cairn::bags {

std::string CheckGroundFilter(bool filter_ground, const std::string& base_frame,
                              const perception::GroundFilterOptions& ground) {
  if (!filter_ground) return "";
  if (base_frame.empty()) return "filter_ground_plane needs a base frame (base_frame_id), got an empty one";
  if (Status g = perception::ValidateGroundFilter(ground); !g.ok()) return g.message();
  return "";
}

}  // namespace cairn::bags

namespace cairn::bags::detail {

namespace {

// octomap_server's filter_ground_plane path (OctomapServer::insertCloudCallback): the cloud in the
// base frame B, the z band there, then ground and obstacles apart; obstacles first in p_W, the
// ground after them. Returns why the cloud is skipped ("": placed).
std::string SplitGround(const tf2::BufferCore& tf, const std::string& W, const BagOptions& options,
                        const ros::Time& stamp, const Eigen::Isometry3d& X_WS, const std::vector<Eigen::Vector3d>& p_S,
                   TopicReport* r, PlacedScan* placed) {
  auto X_WB = Lookup(tf, W, options.base_frame, stamp, options.tf_tolerance);
  if (!X_WB) return "ground filter: " + X_WB.message();
  const Eigen::Isometry3d X_BS = X_WB->inverse() * X_WS;
  std::vector<Eigen::Vector3d> p_B, p_W;
  p_B.reserve(p_S.size()), p_W.reserve(p_S.size());
  for (const auto& p : p_S) {
    const Eigen::Vector3d q = X_BS * p;
    if (q.z() >= options.min_z && q.z() <= options.max_z) {
      p_B.push_back(q);
      p_W.push_back(X_WS * p);
    } else {
      ++r->z_filtered_points;
    }
  }
  auto ground = perception::GroundPoints(p_B, options.ground);
  if (!ground) return "ground filter: " + ground.message();
  for (int pass = 0; pass < 2; ++pass)  // obstacles, then the ground
    for (size_t i = 0; i < p_W.size(); ++i)
      if ((*ground)[i] == (pass == 1)) placed->p_W.push_back(p_W[i]);
  placed->ground = static_cast<size_t>(std::count(ground->begin(), ground->end(), true));
  r->ground_points += static_cast<int64_t>(placed->ground);
  return "";
}

}  // namespace

Status Place(const tf2::BufferCore& tf, const std::string& W, const BagOptions& options, const std::string& topic,
             const std::string& S, const ros::Time& stamp, const std::vector<Eigen::Vector3d>& p_S,
             double max_range, TopicReport* r, const ScanSink& sink, const DecodedRange* cone) {
  auto X_WS = Lookup(tf, W, S, stamp, options.tf_tolerance);
  if (!X_WS) {
    ++r->skipped[X_WS.message()];
    return Status();
  }
  PlacedScan placed;
  placed.topic = topic;
  placed.stamp = stamp.toSec();
  placed.p_WS_W = X_WS->translation();
  placed.max_range = max_range;
  placed.p_W.reserve(p_S.size());
  // Only a PointCloud2 has no range of its own (a LaserScan's range_max > 0; a Range is a cone).
  if (options.filter_ground && !cone && max_range <= 0) {
    if (std::string why = SplitGround(tf, W, options, stamp, *X_WS, p_S, r, &placed); !why.empty()) {
      ++r->skipped[why];
      return Status();
    }
  } else {
    for (const auto& p : p_S) {
      const Eigen::Vector3d p_W = *X_WS * p;
      if (p_W.z() >= options.min_z && p_W.z() <= options.max_z)
        placed.p_W.push_back(p_W);
      else
        ++r->z_filtered_points;
    }
  }
  if (cone) {
    placed.max_range = cone->max_range;
    placed.cone = PlacedCone{X_WS->linear() * Eigen::Vector3d::UnitX(), cone->range, cone->half_angle, cone->no_detection};
    r->no_return_beams += cone->no_detection ? 1 : 0;
  }
  CAIRN_RETURN_IF_ERROR(sink(placed));
  if (r->used == 0) r->first_stamp = placed.stamp;
  r->last_stamp = placed.stamp;
  ++r->used;
  r->points += static_cast<int64_t>(placed.p_W.size());
  return Status();
}

}  // namespace cairn::bags::detail
