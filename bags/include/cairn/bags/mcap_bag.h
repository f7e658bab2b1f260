#pragma once
// ROS 2 bags in MCAP (the default storage since ROS 2 Iron; a `.mcap` file read to the published
// specification) or SQLite (`.db3`), their `cdr` messages decoded with Fast CDR, transforms through tf2::BufferCore as
// for ROS 1 bags (ros1_bag.h).
#include <string>
#include <vector>

#include "cairn/bags/bag.h"
#include "cairn/bags/ros1_bag.h"  // BagInfo

namespace cairn::bags {

bool IsMcapPath(const std::string& path);
/// True for a ROS 2 SQLite bag file (.db3: rosbag2's storage before Iron).
bool IsDb3Path(const std::string& path);
/// True for a rosbag2 bag directory (one holding a metadata.yaml).
bool IsBagDirectoryPath(const std::string& path);

/// As ReadRos1Bags, for ROS 2 bag files, MCAP (.mcap) or SQLite (.db3: its topics and messages
/// tables, in timestamp order); several files are merged by log time, as ROS 1 bags are (each
/// file streamed by its own thread: memory does not grow with their length).
Result<BagReport> ReadMcapBags(const std::vector<std::string>& paths, const BagOptions& options, const ScanSink& sink);

/// `ros2 bag info` of a .mcap or .db3 file or a bag directory (all its files). An MCAP file's
/// summary section answers when it is there and whole (its CRC checked; counts and times from its
/// Statistics, the TF tree from only the chunks that hold /tf or /tf_static); otherwise, and for
/// SQLite, every message is read once. /tf and /tf_static are decoded for the TF tree.
Result<BagInfo> Ros2BagInfo(const std::string& path);

/// Ros1BagInfo or Ros2BagInfo, by the path's name.
Result<BagInfo> ReadBagInfo(const std::string& path);

/// ROS 1 bags (.bag) or ROS 2 bags (.mcap, .db3 files, or a bag directory: metadata.yaml and the
/// files it names, in its order), by their names; one kind at a time.
Result<BagReport> ReadBags(const std::vector<std::string>& paths, const BagOptions& options, const ScanSink& sink);

}  // namespace cairn::bags
