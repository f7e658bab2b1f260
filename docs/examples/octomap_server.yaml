# An octomap_server parameter file as a ROS 2 launch file passes it to octomap_server_node, read
# as it is by `cairnd --ros2 --ros2-params docs/examples/octomap_server.yaml` (docs/ros.md).
octomap_server:
  ros__parameters:
    resolution: 0.1
    frame_id: map
    base_frame_id: base_footprint
    sensor_model:
      max_range: 20.0
      hit: 0.7
      miss: 0.4
      min: 0.12
      max: 0.97
    pointcloud_min_z: -1.0
    pointcloud_max_z: 3.0
    occupancy_min_z: 0.1
    occupancy_max_z: 2.0
    filter_ground_plane: false
    filter_speckles: false
    latch: true
