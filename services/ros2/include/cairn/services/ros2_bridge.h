#pragma once
// cairnd on ROS 2's topics (docs/ros.md, "cairnd on ROS 2"): it reads sensor_msgs/PointCloud2 and
// /tf, /tf_static as a ROS 2 node would (DDS topic rt/<name>, ROS 2's type names: proto/ros2.idl)
// and publishes the map as octomap_server does (/octomap_binary, octomap_msgs/msg/Octomap,
// reliable + transient local: a late rviz2 gets the current map). No ROS installation is needed:
// it is Fast DDS with ROS 2's conventions.
//
// Each cloud is placed through bags::TfBuffer — the transforms and lookup the bag readers use —
// and then goes through MapService::Accept like a sample on Cairn's own sensor topics (validated,
// logged, applied), so the served map equals `cairn build-map` of a bag of the same messages. A
// cloud whose transform has not arrived yet waits for it (at most tf_wait), then is dropped and
// counted.
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/services/dds_config.h"
#include "cairn/services/map_service.h"

namespace cairn::services {

struct Ros2BridgeOptions {
  /// ROS_DOMAIN_ID (ROS 2's default 0); the participant otherwise follows `dds`'s profile.
  int domain_id = 0;
  /// PointCloud2 topics (octomap_server's cloud_in).
  std::vector<std::string> clouds = {"/cloud_in"};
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
};
/// "" or what is wrong with `options` (topic names, periods, the z band).
std::string CheckRos2BridgeOptions(const Ros2BridgeOptions& options);

/// The DDS topic of ROS 2 topic `name`: "/cloud_in" and "cloud_in" are "rt/cloud_in".
std::string Ros2TopicName(const std::string& name);

class Ros2Bridge {
 public:
  /// Starts reading and publishing; an error names what the participant refused.
  static Result<std::unique_ptr<Ros2Bridge>> Start(const Ros2BridgeOptions& options, const DdsConfig& dds,
                                                   MapService* map);
  ~Ros2Bridge();

  struct Counts {
    int64_t clouds = 0;        // PointCloud2 messages received
    int64_t applied = 0;       // accepted into the map
    int64_t rejected = 0;      // undecodable, or refused by MapService (reason logged)
    int64_t no_transform = 0;  // waited tf_wait for a transform that never came
    int64_t overflow = 0;      // dropped unapplied: more than 256 clouds waiting
    int64_t transforms = 0;    // loaded from /tf and /tf_static
    int64_t maps_published = 0;
  };
  Counts counts() const;

 private:
  struct Impl;
  explicit Ros2Bridge(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace cairn::services
