include(GoogleTest)

# One executable per test file; every TEST becomes its own ctest entry (own process).
# Integration tests share the DDS loopback and run one at a time (RESOURCE_LOCK).
function(cairn_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main cairn_warnings ${CAIRN_TEST_LIBS})
  # tests/ (common/) and sim's header-only crater fields (common/random_field.h).
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/sim/include)
  # Tests read bundled data (data/, docs/examples/) from the source tree they were built from.
  target_compile_definitions(${name} PRIVATE CAIRN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(name MATCHES "integration")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 RESOURCE_LOCK dds_loopback)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  endif()
endfunction()

set(CAIRN_TEST_LIBS cairn::geometry)
cairn_test(polygon_test geometry/polygon_test.cc)
cairn_test(obstacle_growth_test geometry/obstacle_growth_test.cc)
cairn_test(stewart_test geometry/stewart_test.cc)
cairn_test(stewart_calibration_test geometry/stewart_calibration_test.cc)
cairn_test(stewart_workspace_test geometry/stewart_workspace_test.cc)
cairn_test(generalized_inverse_test geometry/generalized_inverse_test.cc)
cairn_test(serial_chain_test geometry/serial_chain_test.cc)
cairn_test(state_transfer_test geometry/state_transfer_test.cc)
cairn_test(singularity_test geometry/singularity_test.cc)
cairn_test(manipulability_map_test geometry/manipulability_map_test.cc)

set(CAIRN_TEST_LIBS cairn::planning)
cairn_test(obstacle_map_test planning/obstacle_map_test.cc)
cairn_test(visibility_graph_test planning/visibility_graph_test.cc)
cairn_test(sampling_planner_test planning/sampling_planner_test.cc)
cairn_test(ompl_visibility_graph_test planning/ompl_visibility_graph_test.cc)
target_include_directories(ompl_visibility_graph_test SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(ompl_visibility_graph_test PRIVATE ${OMPL_LIBRARIES})
cairn_test(path_follower_test planning/path_follower_test.cc)
cairn_test(interception_test planning/interception_test.cc)
cairn_test(null_space_avoidance_test planning/null_space_avoidance_test.cc)
cairn_test(arm_world_test planning/arm_world_test.cc)
target_link_libraries(arm_world_test PRIVATE fcl)
cairn_test(arm_interception_test planning/arm_interception_test.cc)
cairn_test(kdl_agreement_test planning/kdl_agreement_test.cc)
target_link_libraries(kdl_agreement_test PRIVATE PkgConfig::KDL)

set(CAIRN_TEST_LIBS cairn::perception)
cairn_test(ultrasonic_ring_test perception/ultrasonic_ring_test.cc)
cairn_test(arc_length_filter_test perception/arc_length_filter_test.cc)
cairn_test(motion_energy_test perception/motion_energy_test.cc)
cairn_test(world_model_test perception/world_model_test.cc)
cairn_test(point_cloud_filters_test perception/point_cloud_filters_test.cc)
cairn_test(map_footprints_test perception/map_footprints_test.cc)
cairn_test(bounded_file_test perception/bounded_file_test.cc)

cairn_test(stereo_test perception/stereo_test.cc)
target_link_libraries(stereo_test PRIVATE cairn::render)

set(CAIRN_TEST_LIBS cairn::services)
cairn_test(json_codec_test services/json_codec_test.cc)
cairn_test(path_handler_test services/path_handler_test.cc)
cairn_test(stewart_json_test services/stewart_json_test.cc)
cairn_test(tracking_queries_test services/tracking_queries_test.cc)
cairn_test(ginv_query_test services/ginv_query_test.cc)
cairn_test(arm_queries_test services/arm_queries_test.cc)
cairn_test(moving_obstacles_test services/moving_obstacles_test.cc)
cairn_test(work_budget_test services/work_budget_test.cc)
cairn_test(map_service_test services/map_service_test.cc)
cairn_test(dds_config_test services/dds_config_test.cc)
target_include_directories(dds_config_test PRIVATE ${PROJECT_SOURCE_DIR}/services/dds/src)
target_link_libraries(dds_config_test PRIVATE fastrtps)

set(CAIRN_TEST_LIBS cairn::render)
cairn_test(plot_test render/plot_test.cc)
target_link_libraries(plot_test PRIVATE PkgConfig::CAIRO)

set(CAIRN_TEST_LIBS cairn::sim)
cairn_test(simulation_test sim/simulation_test.cc)
cairn_test(arm_simulation_test sim/arm_simulation_test.cc)
cairn_test(embree_scene_test sim/embree_scene_test.cc)
target_compile_definitions(embree_scene_test PRIVATE MAKE_WORLD_LOG_PATH="$<TARGET_FILE:make_world_log>")
add_dependencies(embree_scene_test make_world_log)
cairn_test(track_simulation_test sim/track_simulation_test.cc)

set(CAIRN_TEST_LIBS cairn::services cairn::sim cairn::render cairn::testing)
cairn_test(cairnd_integration_test integration/cairnd_integration_test.cc)
cairn_test(examples_integration_test integration/examples_integration_test.cc)
cairn_test(docs_queries_test services/docs_queries_test.cc)
target_compile_definitions(examples_integration_test PRIVATE CAIRND_PATH="$<TARGET_FILE:cairnd>")
add_dependencies(examples_integration_test cairnd)
cairn_test(hostile_integration_test integration/hostile_integration_test.cc)
target_compile_definitions(hostile_integration_test PRIVATE CAIRND_PATH="$<TARGET_FILE:cairnd>")
target_include_directories(hostile_integration_test PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(hostile_integration_test cairnd)
target_compile_definitions(cairnd_integration_test PRIVATE
  CAIRND_PATH="$<TARGET_FILE:cairnd>" CAIRN_PATH="$<TARGET_FILE:cairn>")
add_dependencies(cairnd_integration_test cairnd cairn)

# cairn build-map --mpi under mpirun (1-4 ranks) against the one-process build, byte for byte.
find_program(MPIRUN mpirun REQUIRED)
foreach(case graph cloud log several tiles errors hosts)
  add_test(NAME BuildMapMpi.${case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/build_map_mpi_test.sh $<TARGET_FILE:cairn> ${PROJECT_SOURCE_DIR} ${case})
  set_tests_properties(BuildMapMpi.${case} PROPERTIES TIMEOUT 600 RESOURCE_LOCK mpi_ranks SKIP_RETURN_CODE 77)
endforeach()

# DDS Security end to end (cairn security init, --security), real cairnd and clients; `hosts` on
# network-namespace test hosts with a capture on their bridge.
foreach(case local refusals hosts)
  add_test(NAME Security.${case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/security_test.sh $<TARGET_FILE:cairn> $<TARGET_FILE:cairnd>
            ${PROJECT_SOURCE_DIR} ${case})
  set_tests_properties(Security.${case} PROPERTIES TIMEOUT 300 RESOURCE_LOCK dds_loopback SKIP_RETURN_CODE 77)
endforeach()
add_test(NAME Hosts.DiscoveryServer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/discovery_server_test.sh $<TARGET_FILE:cairn> $<TARGET_FILE:cairnd>
          ${PROJECT_SOURCE_DIR})
set_tests_properties(Hosts.DiscoveryServer PROPERTIES TIMEOUT 300 RESOURCE_LOCK dds_loopback SKIP_RETURN_CODE 77)

# A sensor stream across test hosts under faults: a 10 s link cut. (The 5 % loss case,
# faults_test.sh ... loss, passed 11 of 14 runs here; three ended with one sample of 10,164
# unanswered after 60 s. It stays out of the suite until that is explained: docs/security.md.)
foreach(case cut)
  add_test(NAME Faults.${case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/faults_test.sh $<TARGET_FILE:cairn> $<TARGET_FILE:cairnd>
            ${PROJECT_SOURCE_DIR} ${case})
  set_tests_properties(Faults.${case} PROPERTIES TIMEOUT 600 RESOURCE_LOCK dds_loopback SKIP_RETURN_CODE 77)
endforeach()
