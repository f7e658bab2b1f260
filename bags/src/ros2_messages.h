#pragma once
// Internal to bags/: ROS 2 messages from their CDR bytes (Fast CDR; either endianness, as the
// encapsulation header says). Sequence lengths are checked against the bytes left before anything
// is allocated.
#include <geometry_msgs/TransformStamped.h>

#include <cstdint>
#include <string>
#include <vector>

#include "cairn/bags/laser_scan.h"
#include "cairn/bags/point_cloud2.h"
#include "cairn/bags/range.h"
#include "cairn/bags/ros2_header.h"
#include "cairn/common/result.h"

namespace cairn::bags::detail {

using bags::Ros2Header;

struct Ros2Cloud {
  Ros2Header header;
  PointCloud2View view;      // view.data points into `bytes`
  std::vector<uint8_t> bytes;
};
struct Ros2Scan {
  Ros2Header header;
  LaserScanView view;        // view.ranges points into `ranges`
  std::vector<float> ranges;
};

struct Ros2Range {
  Ros2Header header;
  RangeView view;
};

Result<Ros2Cloud> DecodeRos2PointCloud2(const uint8_t* data, size_t size);
Result<Ros2Scan> DecodeRos2LaserScan(const uint8_t* data, size_t size);
Result<Ros2Range> DecodeRos2Range(const uint8_t* data, size_t size);
/// tf2_msgs/msg/TFMessage as ROS 1 TransformStamped values, for tf2::BufferCore.
Result<std::vector<geometry_msgs::TransformStamped>> DecodeRos2TfMessage(const uint8_t* data, size_t size);

}  // namespace cairn::bags::detail
