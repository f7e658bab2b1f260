add_library(cairn_planning
  src/path_status.cc
  src/obstacle_map.cc
  src/visibility_graph.cc
  src/brute_force_planner.cc
  src/path_planner.cc
  src/path_follower.cc
  src/interception.cc
  src/null_space_avoidance.cc
  src/arm_world.cc
  src/arm_interception.cc
  src/moving_obstacles.cc
  src/sampling_planner.cc
  src/ompl_visibility_graph.cc
  src/ompl_setup.cc
)
add_library(cairn::planning ALIAS cairn_planning)
target_include_directories(cairn_planning PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(cairn_planning SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(cairn_planning PUBLIC cairn::geometry Threads::Threads PRIVATE fcl ${OCTOMAP_LIBRARIES} cairn_warnings)
# OMPL (Debian's libompl-dev 1.5.2): its old-style config gives variables, not targets.
target_include_directories(cairn_planning SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(cairn_planning PRIVATE ${OMPL_LIBRARIES})
