add_library(cairn_planning
  src/path_status.cc
  src/obstacle_map.cc
  src/visibility_graph.cc
  src/brute_force_planner.cc
  src/path_planner.cc
  src/path_follower.cc
  src/interception.cc
)
add_library(cairn::planning ALIAS cairn_planning)
target_include_directories(cairn_planning PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cairn_planning PUBLIC cairn::geometry Threads::Threads PRIVATE cairn_warnings)
