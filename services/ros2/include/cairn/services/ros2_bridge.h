#pragma once
// cairnd on ROS 2's topics (docs/ros.md, "cairnd on ROS 2"): it reads sensor_msgs/PointCloud2,
// LaserScan and Range topics and /tf, /tf_static as a ROS 2 node would (DDS topic rt/<name>, ROS
// 2's type names: proto/ros2.idl) and publishes the map as octomap_server does: /octomap_binary and
// /octomap_full (octomap_msgs/msg/Octomap), /projected_map (nav_msgs/msg/OccupancyGrid) and
// /occupied_cells_vis_array (visualization_msgs/msg/MarkerArray), reliable + transient local, keep
// last 1 (a late rviz2 gets the current map). No ROS installation is needed: it is Fast DDS with
// ROS 2's conventions.
//
// Each sample is placed through bags::TfBuffer — the transforms and lookup the bag readers use —
// and then goes through MapService::Accept like a sample on Cairn's own sensor topics (validated,
// logged, applied), so the served map equals `cairn build-map` of a bag of the same messages. A
// sample whose transform has not arrived yet waits for it (at most tf_wait), then is dropped and
// counted; the counts are in the `stats` map query's `ingest`.
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/perception/ground_filter.h"
#include "cairn/perception/world_model.h"
#include "cairn/services/dds_config.h"
#include "cairn/services/map_service.h"

namespace cairn::services {

struct Ros2BridgeOptions {
  /// ROS_DOMAIN_ID (ROS 2's default 0); the participant otherwise follows `dds`'s profile.
  int domain_id = 0;
  /// PointCloud2 topics (octomap_server's cloud_in); LaserScan and Range topics (none by default).
  std::vector<std::string> clouds = {"/cloud_in"};
  std::vector<std::string> scans, ranges;
  /// ROS_LOCALHOST_ONLY=1 / ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST: the ROS 2 participant uses
  /// loopback only, whatever cairnd's own profile (Ros2LocalhostOnly reads the environment).
  bool localhost_only = false;
  /// The map's frame (octomap_server's frame_id).
  std::string frame_id = "map";
  /// [s] how long a cloud waits for its transform.
  double tf_wait = 1.0;
  /// [s] the least time between two maps published (only when the map changed).
  double map_period = 1.0;
  /// octomap_server's sensor_model/max_range [m] (< 0: none) and pointcloud_min_z / max_z.
  double max_range = -1;
  double min_z = -std::numeric_limits<double>::infinity();
  double max_z = std::numeric_limits<double>::infinity();
  /// octomap_server's occupancy_min_z / occupancy_max_z: the leaves that /projected_map and
  /// /occupied_cells_vis_array show.
  double occupancy_min_z = -std::numeric_limits<double>::infinity();
  double occupancy_max_z = std::numeric_limits<double>::infinity();
  /// octomap_server's filter_speckles: lone occupied voxels left out of /projected_map and the
  /// markers (perception/map_display.h).
  bool filter_speckles = false;
  /// octomap_server's sensor_model.{hit,miss,min,max}: the inverse sensor model of the clouds and
  /// scans; OctoMap's by default (0.7, 0.4, 0.1192, 0.971; octomap_server's own defaults for min
  /// and max are 0.12 and 0.97). Another model is written to the log with each sample.
  perception::SensorModel sensor_model;
  /// octomap_server's filter_ground_plane, base_frame_id and ground_filter.*: each PointCloud2 is
  /// split into ground (only cleared) and obstacles in the base frame, where the z band then
  /// applies (bags/bag.h, BagOptions::filter_ground: the same code as `cairn build-map`).
  bool filter_ground = false;
  std::string base_frame = "base_footprint";
  perception::GroundFilterOptions ground;
  /// octomap_server's latch: the map topics keep their last message for late joiners (transient
  /// local); false: volatile.
  bool latch = true;
};
/// "" or what is wrong with `options` (topic names, periods, the z band).
std::string CheckRos2BridgeOptions(const Ros2BridgeOptions& options);

/// The DDS topic of ROS 2 topic `name`: "/cloud_in" and "cloud_in" are "rt/cloud_in".
std::string Ros2TopicName(const std::string& name);

/// Whether ROS 2's environment asks for localhost-only discovery: ROS_LOCALHOST_ONLY=1 (Humble)
/// or ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST (Iron and later, which wins when both are set);
/// SUBNET, SYSTEM_DEFAULT or unset: no. OFF and unknown values are refused with the reason.
Result<bool> Ros2LocalhostOnly(const char* localhost_only, const char* discovery_range);

class Ros2Bridge {
 public:
  /// Starts reading and publishing; an error names what the participant refused.
  static Result<std::unique_ptr<Ros2Bridge>> Start(const Ros2BridgeOptions& options, const DdsConfig& dds,
                                                   MapService* map);
  ~Ros2Bridge();

  /// Also reported to the map service (source "ros2") at every change.
  IngestCountsMsg counts() const;

 private:
  struct Impl;
  explicit Ros2Bridge(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace cairn::services
