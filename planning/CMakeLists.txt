# OMPL (Debian's libompl-dev 1.5.2): its old-style config gives variables, not targets.
cairn_module(cairn_planning ALIAS planning
  SOURCES src/obstacle_map.cc src/visibility_graph.cc src/brute_force_planner.cc
          src/path_planner.cc src/path_follower.cc src/interception.cc src/null_space_avoidance.cc
          src/arm_world.cc src/arm_interception.cc src/moving_obstacles.cc src/sampling_planner.cc
          src/ompl_visibility_graph.cc src/ompl_setup.cc src/ompl_seeding.cc src/arm_motion_planner.cc src/dubins_state_space.cc
  PUBLIC cairn::geometry Threads::Threads
  PRIVATE fcl ${OCTOMAP_LIBRARIES} ${OMPL_LIBRARIES}
  SYSTEM_INCLUDES ${OCTOMAP_INCLUDE_DIRS} ${OMPL_INCLUDE_DIRS})
