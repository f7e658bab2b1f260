#pragma once
// ROS 1 bags (format 2.0; chunks uncompressed, bz2 or lz4) through Debian's rosbag_storage, with
// transforms from tf2::BufferCore: linear + slerp interpolation between /tf samples, chained
// through /tf_static.
#include <string>
#include <vector>

#include "cairn/bags/bag.h"

namespace cairn::bags {

/// True for a path naming a ROS 1 bag (.bag).
bool IsRos1BagPath(const std::string& path);

/// Reads the bags `paths` together, in stamp order: first their transforms, then every sample of
/// the chosen topics, placed and handed to `sink`. A report with no topics read means the bags
/// hold no PointCloud2 or LaserScan topic (other_topics says what they hold); `sink` is not
/// called then. An unreadable bag is an error naming it.
///
/// rosbag_storage trusts a bag's index: a damaged offset makes it read past its buffers (1 crash
/// in 200 randomly damaged bags, 2026-12-24). So the bags are read in a child process that
/// streams the placed samples back; if it dies, the answer is an error naming the bags and the
/// signal, and this process goes on.
Result<BagReport> ReadRos1Bags(const std::vector<std::string>& paths, const BagOptions& options,
                               const ScanSink& sink);

/// What `cairn bag-info` shows of a bag, as `rosbag info` / `ros2 bag info` do.
struct BagInfo {
  struct Topic {
    std::string type;
    int64_t messages = 0;
    std::string serialization;  // ROS 2: the messages' encoding (cdr); ROS 1: empty
  };
  struct Edge {  // one parent -> child transform of the TF tree
    std::string parent, child;
    bool is_static = false;
    int64_t samples = 0;
  };
  std::string path;
  std::string storage;  // rosbag (ROS 1 bag 2.0), mcap or sqlite3
  std::vector<std::string> files;  // a ROS 2 bag directory's storage files
  bool summary_used = false;       // every file an MCAP whose summary answered (else scanned)
  int64_t bytes = 0, messages = 0;
  double start = 0, end = 0;  // record times [s]
  std::map<std::string, Topic> topics;
  std::vector<Edge> tf_tree;
};

/// Reads the bag's index and its /tf and /tf_static samples (not the other messages), in a child
/// process as ReadRos1Bags.
Result<BagInfo> Ros1BagInfo(const std::string& path);

/// The same, in this process (the child's work; a damaged bag can crash it).
Result<BagReport> ReadRos1BagsInProcess(const std::vector<std::string>& paths, const BagOptions& options,
                                        const ScanSink& sink);
Result<BagInfo> Ros1BagInfoInProcess(const std::string& path);

}  // namespace cairn::bags
