#pragma once
// Robot logs as they are: samples of sensor_msgs/PointCloud2, LaserScan and Range topics, placed
// in a fixed frame by the bag's own /tf and /tf_static (docs/ros.md). The reader of each bag
// format (ros1_bag.h, mcap_bag.h) hands every placed sample to a sink, one at a time.
#include <Eigen/Core>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/perception/ground_filter.h"

namespace cairn::bags {

struct BagOptions {
  /// Topics to read; empty: every PointCloud2, LaserScan and Range topic of the bag.
  std::vector<std::string> topics;
  /// The frame W the map is built in; empty: "map" if the bag's TF tree has it, else "odom".
  std::string fixed_frame;
  /// [s] A sample stamped at most this much after the newest transform of its frame uses that
  /// transform; beyond it (or before the first transform) the sample is skipped and counted.
  double tf_tolerance = 0;
  /// [m] octomap_server's pointcloud_min_z / pointcloud_max_z: PointCloud2 and LaserScan points
  /// whose z in W lies outside [min_z, max_z] are dropped before insertion (no ray is cast to
  /// them) and counted. A Range cone is not filtered.
  double min_z = -std::numeric_limits<double>::infinity();
  double max_z = std::numeric_limits<double>::infinity();
  /// octomap_server's filter_ground_plane: each PointCloud2 is taken into `base_frame` (its
  /// base_frame_id) at its stamp, the z band above applies there instead of in W, and PCL's plane
  /// segmentation (perception/ground_filter.h, `ground`) splits it into ground and obstacles.
  /// Ground points only clear the rays to them. A cloud whose base frame cannot be looked up is
  /// skipped with the reason (octomap_server drops it too). LaserScan and Range are not filtered.
  bool filter_ground = false;
  std::string base_frame = "base_footprint";
  perception::GroundFilterOptions ground;
};

/// "" or why a ground filter with these settings cannot run (an empty base frame, options out of
/// range); nothing to check when it is off. build-map's and cairnd --ros2's settings alike.
std::string CheckGroundFilter(bool filter_ground, const std::string& base_frame,
                              const perception::GroundFilterOptions& ground);

/// A sensor_msgs/Range reading in W (range.h): the cone of the ultrasonic model along its
/// frame's +x axis.
struct PlacedCone {
  Eigen::Vector3d axis_W = Eigen::Vector3d::UnitX();  // unit
  double range = 0;                                    // [m]; max_range for no detection
  double half_angle = 0;                               // [rad]
  bool no_detection = false;
};

/// One sample in the fixed frame W.
struct PlacedScan {
  std::string topic;
  double stamp = 0;                   // header.stamp [s]
  Eigen::Vector3d p_WS_W = Eigen::Vector3d::Zero();  // the sensor frame's origin: where rays start
  std::vector<Eigen::Vector3d> p_W;   // the sample's points
  /// The last `ground` points of p_W are ground (BagOptions::filter_ground): the rays to them are
  /// free, they are not occupied.
  size_t ground = 0;
  double max_range = -1;              // a LaserScan's range_max (no-return beams reach it, free); a Range's max_range
  std::optional<PlacedCone> cone;     // a Range reading (then p_W is empty)
};

/// What became of one topic's messages.
struct TopicReport {
  std::string type;
  int64_t messages = 0, used = 0, points = 0;
  int64_t nonfinite_points = 0, no_return_beams = 0, invalid_beams = 0;  // Range: no-detection readings are no_return_beams
  int64_t z_filtered_points = 0;  // dropped by BagOptions::min_z / max_z
  int64_t ground_points = 0;      // found ground by BagOptions::filter_ground (only cleared)
  std::map<std::string, int64_t> skipped;  // reason -> messages
  double first_stamp = 0, last_stamp = 0;  // of the used messages
};

struct BagReport {
  std::string fixed_frame, fixed_frame_reason;
  std::map<std::string, TopicReport> topics;       // the topics read
  std::map<std::string, std::string> other_topics;  // topic -> type, not read
  int64_t tf_transforms = 0, tf_static_transforms = 0;
  int64_t messages = 0;  // every message of the bags
};

/// Receives each placed sample; an error stops the read.
using ScanSink = std::function<Status(const PlacedScan&)>;

}  // namespace cairn::bags
