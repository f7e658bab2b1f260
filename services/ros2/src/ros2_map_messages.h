#pragma once
// Internal: the map as octomap_server publishes it (octomap_msgs, nav_msgs, visualization_msgs;
// docs/ros.md, "cairnd on ROS 2"), from one reading of the world map.
#include <string>

#include "cairn/bags/ros2_header.h"
#include "cairn/perception/world_model.h"
#include "cairn/proto/ros2.h"

namespace cairn::services::ros2 {

using MapHeader = bags::Ros2Header;  // the header of every map message it writes

/// octomap_msgs' binaryMapToMsg: id "OcTree", binary, the .bt stream's data part.
::octomap_msgs::msg::dds_::Octomap_ BinaryMapMessage(const perception::WorldModel& map, const MapHeader& h);
/// octomap_msgs' fullMapToMsg: id "OcTree", not binary, OcTree::writeData.
::octomap_msgs::msg::dds_::Octomap_ FullMapMessage(const perception::WorldModel& map, const MapHeader& h);

struct DisplayMessages {
  ::nav_msgs::msg::dds_::OccupancyGrid_ projected;
  ::visualization_msgs::msg::dds_::MarkerArray_ occupied;
};
/// projected_map and occupied_cells_vis_array over the leaves meeting [min_z, max_z]: one
/// CUBE_LIST per depth 0..16 (namespace "map", id = depth, cube edge = that depth's node size;
/// DELETE when the depth has no cube), each cube coloured by its height over the map's z extent
/// as octomap_server's height map does.
DisplayMessages DisplayMessagesOf(const perception::WorldModel& map, const MapHeader& h, double min_z, double max_z,
                                  bool filter_speckles);

/// octomap_server's heightMapColor: hue h (0..1, wrapping) at full saturation and value.
::std_msgs::msg::dds_::ColorRGBA_ HeightColor(double h);

}  // namespace cairn::services::ros2
