#pragma once
// write_ros1_bags.py's JSON messages (every message of a test bag as values) as the ROS 2 types of
// proto/ros2.idl, for the tests' and benchmarks' Fast DDS ROS 2 nodes.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cairn/proto/ros2.h"

namespace cairn::ros2_testing {

template <typename Header>
inline void StampFrom(const nlohmann::json& h, Header* out) {
  out->stamp().sec(h["stamp"]["sec"].get<int32_t>());
  out->stamp().nanosec(h["stamp"]["nanosec"].get<uint32_t>());
  out->frame_id(h["frame_id"].get<std::string>());
}

inline ::tf2_msgs::msg::dds_::TFMessage_ TfFrom(const nlohmann::json& m) {
  ::tf2_msgs::msg::dds_::TFMessage_ out;
  for (const auto& t : m["transforms"]) {
    ::geometry_msgs::msg::dds_::TransformStamped_ s;
    StampFrom(t["header"], &s.header());
    s.child_frame_id(t["child_frame_id"].get<std::string>());
    const auto v = t["translation"].get<std::vector<double>>(), q = t["rotation"].get<std::vector<double>>();
    s.transform().translation().x(v[0]), s.transform().translation().y(v[1]), s.transform().translation().z(v[2]);
    s.transform().rotation().x(q[0]), s.transform().rotation().y(q[1]), s.transform().rotation().z(q[2]);
    s.transform().rotation().w(q[3]);
    out.transforms().push_back(s);
  }
  return out;
}

inline ::sensor_msgs::msg::dds_::PointCloud2_ CloudFrom(const nlohmann::json& c) {
  ::sensor_msgs::msg::dds_::PointCloud2_ out;
  StampFrom(c["header"], &out.header());
  out.height(c["height"]), out.width(c["width"]), out.point_step(c["point_step"]), out.row_step(c["row_step"]);
  out.is_bigendian(c["is_bigendian"]), out.is_dense(c["is_dense"]);
  for (const auto& f : c["fields"]) {
    ::sensor_msgs::msg::dds_::PointField_ p;
    p.name(f["name"].get<std::string>()), p.offset(f["offset"]), p.datatype(f["datatype"]), p.count(f["count"]);
    out.fields().push_back(p);
  }
  out.data(c["data"].get<std::vector<uint8_t>>());
  return out;
}

}  // namespace cairn::ros2_testing
