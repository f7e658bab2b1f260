# Robot logs as they are: ROS bags (issue "The logs robots already have"). The message decoding
# (point_cloud2, laser_scan) knows no ROS library; the ROS 1 reader uses Debian's rosbag_storage
# and tf2, whose headers sit in per-package folders (pluginlib, class_loader, rcpputils, ...).
cairn_module(cairn_bags_messages
  SOURCES src/point_cloud2.cc src/laser_scan.cc src/range.cc
  PUBLIC cairn::geometry)
set(CAIRN_ROS1_INCLUDES /usr/include/pluginlib /usr/include/class_loader /usr/include/rcpputils
    /usr/include/rcutils /usr/include/ament_index_cpp /usr/include/tinyxml2 CACHE INTERNAL "ROS 1 header folders")
find_library(ROSBAG_STORAGE rosbag_storage REQUIRED)
find_library(ROSCPP_SERIALIZATION roscpp_serialization REQUIRED)
find_library(ROSTIME rostime REQUIRED)
find_library(ROS_CPP_COMMON cpp_common REQUIRED)
find_library(CONSOLE_BRIDGE console_bridge REQUIRED)
find_library(TF2 tf2 REQUIRED)
find_library(LZ4 lz4 REQUIRED)
find_library(ZSTD zstd REQUIRED)
cairn_module(cairn_bags
  ALIAS bags
  SOURCES src/ros1_bag.cc src/isolated_reader.cc src/placement.cc src/mcap_reader.cc src/mcap_bag.cc src/ros2_messages.cc src/ros2_files.cc src/db3_reader.cc src/bag_directory.cc src/tf_buffer.cc
  SRC_INCLUDE src
  PUBLIC cairn_bags_messages cairn_perception_sensors
  PRIVATE Threads::Threads ${ROSBAG_STORAGE} ${ROSCPP_SERIALIZATION} ${ROSTIME} ${ROS_CPP_COMMON} ${CONSOLE_BRIDGE} ${TF2} ${LZ4} ${ZSTD} z fastcdr sqlite3 yaml-cpp
  SYSTEM_INCLUDES ${CAIRN_ROS1_INCLUDES})
