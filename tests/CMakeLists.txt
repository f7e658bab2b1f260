include(GoogleTest)

# One executable per test file; every TEST becomes its own ctest entry (own process).
# Integration tests share the DDS loopback and run one at a time (RESOURCE_LOCK).
function(cairn_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main cairn_warnings ${CAIRN_TEST_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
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

set(CAIRN_TEST_LIBS cairn::planning)
cairn_test(obstacle_map_test planning/obstacle_map_test.cc)
cairn_test(visibility_graph_test planning/visibility_graph_test.cc)
cairn_test(path_follower_test planning/path_follower_test.cc)
cairn_test(interception_test planning/interception_test.cc)

set(CAIRN_TEST_LIBS cairn::perception)
cairn_test(ultrasonic_ring_test perception/ultrasonic_ring_test.cc)
cairn_test(arc_length_filter_test perception/arc_length_filter_test.cc)
cairn_test(motion_energy_test perception/motion_energy_test.cc)

set(CAIRN_TEST_LIBS cairn::services)
cairn_test(json_codec_test services/json_codec_test.cc)
cairn_test(simulation_test services/simulation_test.cc)
cairn_test(path_handler_test services/path_handler_test.cc)
cairn_test(stewart_json_test services/stewart_json_test.cc)
cairn_test(tracking_queries_test services/tracking_queries_test.cc)
cairn_test(ginv_query_test services/ginv_query_test.cc)
cairn_test(track_simulation_test services/track_simulation_test.cc)

set(CAIRN_TEST_LIBS cairn::services)
cairn_test(cairnd_integration_test integration/cairnd_integration_test.cc)
target_compile_definitions(cairnd_integration_test PRIVATE
  CAIRND_PATH="$<TARGET_FILE:cairnd>" CAIRN_PATH="$<TARGET_FILE:cairn>")
add_dependencies(cairnd_integration_test cairnd cairn)
