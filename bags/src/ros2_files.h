#pragma once
// Internal to bags/: the messages of ROS 2 bag files, whatever their storage (MCAP, SQLite), one
// file at a time or several merged in record-time order.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "cairn/common/result.h"

namespace cairn::bags::detail {

struct Ros2Message {
  const std::string& topic;
  const std::string& type;      // e.g. sensor_msgs/msg/PointCloud2
  const std::string& encoding;  // cdr
  const uint8_t* data;
  size_t size;
  uint64_t log_time;  // [ns]
};
using Ros2Visitor = std::function<Status(const Ros2Message&)>;

/// Every message of one .mcap or .db3 file, in file order (an MCAP) or timestamp order (SQLite).
Status ForEachMessage(const std::string& path, const Ros2Visitor& visit);

/// Every message of `paths`, merged by log time (ties: the earlier file in `paths` first), as
/// `rosbag play` merges bags: each file is read by its own thread into a queue of at most
/// kMergeQueue messages, so memory does not grow with the files' length. One file: read directly.
Status ForEachMessageInLogTimeOrder(const std::vector<std::string>& paths, const Ros2Visitor& visit);
inline constexpr size_t kMergeQueue = 8;

}  // namespace cairn::bags::detail
