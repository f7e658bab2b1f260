# Three sub-targets, one include tree:
#   map       the OctoMap world model, point-cloud and map files, map footprints
#   sensors   what turns sensor data into points or rays: PCL cloud filters and ground plane, sonar and skin
#             sensor models, Walsh-coefficient stereo (2D/2)
#   tracking  moving objects (Allen et al. 1991): arc-length/bending filter, streaming chain,
#             motion energy; the ultrasonic ring (2A/1)
# cairn::perception is all three.
cairn_module(cairn_perception_map SRC_INCLUDE src
  SOURCES src/world_model.cc src/ray_keys.cc src/bt_writer.cc src/bounded_file.cc src/point_cloud_io.cc src/map_footprints.cc src/map_display.cc
  PUBLIC cairn::geometry
  PRIVATE ${OCTOMAP_LIBRARIES} Threads::Threads
  SYSTEM_INCLUDES ${OCTOMAP_INCLUDE_DIRS})
# Only the PCL components used: io and visualization would drag in VTK (and MPI).
cairn_module(cairn_perception_sensors SRC_INCLUDE src
  SOURCES src/point_cloud_filters.cc src/ground_filter.cc src/range_sensor_models.cc src/walsh_stereo.cc
  PUBLIC cairn::geometry
  PRIVATE ${PCL_LIBRARIES} ${PCL_SEGMENTATION_LIBRARY} Threads::Threads
  SYSTEM_INCLUDES ${PCL_INCLUDE_DIRS})
cairn_module(cairn_perception_tracking SRC_INCLUDE src
  SOURCES src/ultrasonic_ring.cc src/arc_length_filter.cc src/streaming_track_filter.cc src/motion_energy.cc
  PUBLIC cairn::geometry)

add_library(cairn_perception INTERFACE)
add_library(cairn::perception ALIAS cairn_perception)
target_link_libraries(cairn_perception INTERFACE cairn_perception_map cairn_perception_sensors cairn_perception_tracking)
