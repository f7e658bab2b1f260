#pragma once
// ROS 2's std_msgs/Header: a builtin_interfaces/Time stamp and a frame id. The bag readers decode
// it from CDR; cairnd --ros2 writes it on the map topics it publishes.
#include <cstdint>
#include <string>

namespace cairn::bags {

struct Ros2Header {
  int32_t sec = 0;
  uint32_t nanosec = 0;
  std::string frame_id;
};

}  // namespace cairn::bags
