// octomap_server's ROS 2 parameter file as cairnd --ros2-params reads it: nested and dotted names,
// the parameters honoured with octomap_server's meaning, the others refused unless at the value
// that means what cairnd does — never ignored in silence.
#include "cairn/services/ros2_params.h"

#include <gtest/gtest.h>

namespace cairn::services {
namespace {

Result<OctomapServerParams> Parse(const std::string& params, const std::string& node = "") {
  return ParseOctomapServerParams(params, Ros2BridgeOptions{}, node, "test.yaml");
}

TEST(OctomapServerParams, HonouredParametersNestedOrDotted) {
  auto p = Parse(R"(
octomap_server:
  ros__parameters:
    resolution: 0.05
    frame_id: odom
    sensor_model:
      max_range: 5.0
      hit: 0.8
      miss: 0.35
      min: 0.12
      max: 0.97
    pointcloud_min_z: -0.5
    pointcloud_max_z: 2.0
    occupancy_min_z: 0.1
    occupancy_max_z: 1.8
    latch: false
    filter_speckles: true
    filter_ground_plane: true
    ground_filter.distance: 0.03
    ground_filter.angle: 0.2
    ground_filter.plane_distance: 0.1
    base_frame_id: base_link
)");
  ASSERT_TRUE(p) << p.message();
  EXPECT_DOUBLE_EQ(*p->resolution, 0.05);
  EXPECT_EQ(p->bridge.frame_id, "odom");
  EXPECT_DOUBLE_EQ(p->bridge.max_range, 5.0);
  EXPECT_DOUBLE_EQ(p->bridge.min_z, -0.5);
  EXPECT_DOUBLE_EQ(p->bridge.max_z, 2.0);
  EXPECT_DOUBLE_EQ(p->bridge.occupancy_min_z, 0.1);
  EXPECT_DOUBLE_EQ(p->bridge.occupancy_max_z, 1.8);
  EXPECT_FALSE(p->bridge.latch);
  EXPECT_TRUE(p->bridge.filter_speckles);
  // The sensor model as given (octomap_server's 0.12 is 0.12, not OctoMap's 0.1192).
  EXPECT_EQ(p->bridge.sensor_model, (perception::SensorModel{0.8, 0.35, 0.12, 0.97}));
  EXPECT_TRUE(p->bridge.filter_ground);
  EXPECT_EQ(p->bridge.base_frame, "base_link");
  EXPECT_DOUBLE_EQ(p->bridge.ground.distance, 0.03);
  EXPECT_DOUBLE_EQ(p->bridge.ground.angle, 0.2);
  EXPECT_DOUBLE_EQ(p->bridge.ground.plane_distance, 0.1);
  EXPECT_TRUE(p->notes.empty()) << p->notes.front();
  EXPECT_EQ(p->bridge.clouds, std::vector<std::string>{"/cloud_in"});  // not a parameter: kept
}

TEST(OctomapServerParams, WhatCairndDoesNotDoIsRefusedWithTheReason) {
  const std::pair<const char*, const char*> refused[] = {
      {"sensor_model:\n      hit: 0.45", "prob_miss < 0.5 < prob_hit"},
      {"sensor_model:\n      min: 0.9\n      max: 0.8", "clamp_min must be below clamp_max"},
      {"filter_ground_plane: yes please", "true or false"},
      {"filter_ground_plane: true\n    ground_filter.angle: 2", "ground_filter.angle"},
      {"filter_ground_plane: true\n    base_frame_id: ''", "base_frame_id"},
      {"publish_free_space: true", "free_cells"},
      {"max_depth: 14", "full depth"},
      {"resolution: -1", "> 0"},
      {"resolution: fine", "must be a number"},
      {"latch: maybe", "true or false"},
      {"occupancy_min_z: 2\n    occupancy_max_z: 1", "occupancy_min_z must be below"},
      {"frame_idd: map", "unknown octomap_server parameter 'frame_idd'"},
  };
  for (const auto& [line, why] : refused) {
    auto p = Parse(std::string("octomap_server:\n  ros__parameters:\n    ") + line + "\n");
    ASSERT_FALSE(p) << line;
    EXPECT_NE(p.message().find(why), std::string::npos) << line << ": " << p.message();
    EXPECT_EQ(p.message().rfind("test.yaml: ", 0), 0u) << p.message();
  }
}

TEST(OctomapServerParams, TheNodeIsFoundOrNamed) {
  EXPECT_TRUE(Parse("my_mapper:\n  ros__parameters:\n    resolution: 0.2\n"));
  EXPECT_TRUE(Parse("/**:\n  ros__parameters:\n    resolution: 0.2\nother:\n  ros__parameters: {}\n"));
  const auto two = Parse("a:\n  ros__parameters: {}\nb:\n  ros__parameters: {}\n");
  ASSERT_FALSE(two);
  EXPECT_NE(two.message().find("--ros2-node"), std::string::npos) << two.message();
  EXPECT_TRUE(Parse("a:\n  ros__parameters: {}\nb:\n  ros__parameters: {}\n", "b"));
  EXPECT_FALSE(Parse("[1, 2]"));
  EXPECT_FALSE(Parse("key: [unclosed"));
}

}  // namespace
}  // namespace cairn::services
