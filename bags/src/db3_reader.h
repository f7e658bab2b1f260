#pragma once
// Internal to bags/: rosbag2's SQLite storage (`.db3`): its `topics` table (id, name, type,
// serialization_format) and `messages` table (topic_id, timestamp, data), read in timestamp order
// through SQLite, one row at a time.
#include <cstdint>
#include <functional>
#include <string>

#include "cairn/common/result.h"

namespace cairn::bags::detail {

struct Db3Message {
  const std::string& topic;
  const std::string& type;
  const std::string& encoding;
  const uint8_t* data;
  size_t size;
  uint64_t log_time;  // [ns]
};

Status ForEachDb3Message(const std::string& path, const std::function<Status(const Db3Message&)>& visit);

}  // namespace cairn::bags::detail
