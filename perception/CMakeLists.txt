add_library(cairn_perception
  src/ultrasonic_ring.cc
  src/arc_length_filter.cc
  src/streaming_track_filter.cc
  src/world_model.cc
  src/point_cloud_io.cc
  src/point_cloud_filters.cc
  src/map_footprints.cc
  src/range_sensor_models.cc
  src/walsh_stereo.cc
  src/motion_energy.cc
)
add_library(cairn::perception ALIAS cairn_perception)
target_include_directories(cairn_perception PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(cairn_perception SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_include_directories(cairn_perception SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(cairn_perception PRIVATE ${PCL_LIBRARIES})
target_link_libraries(cairn_perception PUBLIC cairn::geometry PRIVATE ${OCTOMAP_LIBRARIES} Threads::Threads cairn_warnings)
