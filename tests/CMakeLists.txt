include(GoogleTest)

# One executable per test file; every TEST becomes its own ctest entry (own process).
# Integration tests run side by side: each takes a DDS domain of its own (testing/server.h's
# FreeDomain, scaffold.sh's free_domain) and the namespace-host tests have networks of their own.
# Only the CPU-heavy ones (many processes, load or timing bounds) hold the `heavy` lock, so two of
# them never share this 2-core machine; COST starts the long ones first.
# ::testing::TempDir() is this build's test-tmp/ (TEST_TMPDIR), not /tmp: what a test leaves
# behind stays with the build, and scripts/test empties it before each run.
set(CAIRN_TEST_TMPDIR ${CMAKE_BINARY_DIR}/test-tmp)
file(MAKE_DIRECTORY ${CAIRN_TEST_TMPDIR})
# One precompiled header for every test: gtest, Eigen, nlohmann::json and the standard headers
# they share cost each test file 5-7 s of parsing otherwise (cold CI builds them twice). Same
# flags and definitions as the tests (REUSE_FROM needs that).
add_library(cairn_test_pch OBJECT common/pch.cc)
target_link_libraries(cairn_test_pch PRIVATE GTest::gtest cairn_warnings Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_definitions(cairn_test_pch PRIVATE CAIRN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_precompile_headers(cairn_test_pch PRIVATE <gtest/gtest.h> <Eigen/Dense> <Eigen/Geometry>
  <nlohmann/json.hpp> <algorithm> <chrono> <cmath> <filesystem> <fstream> <functional> <map> <memory> <random>
  <set> <sstream> <string> <thread> <vector>)
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  target_compile_options(cairn_test_pch PRIVATE -Xclang -fno-pch-timestamp)  # so ccache can cache its users
endif()
# No fuzzer links a test file: under CAIRN_FUZZ they build without libFuzzer's coverage
# instrumentation (5-10 % of their compile time), which stays on in the libraries. (-O0 for test
# files was tried: half the compile time, but tests whose own code does heavy checking got up to
# 5x slower — ArmMotionPlanner.PathsKeepClearOfOctoMapVoxels past its 300 s limit.)
if(CAIRN_FUZZ)
  set(CAIRN_TEST_COMPILE_OPTIONS -fno-sanitize=fuzzer-no-link)
  target_compile_options(cairn_test_pch PRIVATE ${CAIRN_TEST_COMPILE_OPTIONS})  # REUSE_FROM: same flags
endif()
# Every gtest case: a 300 s limit and TempDir() in test-tmp/.
set(CAIRN_TEST_PROPERTIES TIMEOUT 300 ENVIRONMENT TEST_TMPDIR=${CAIRN_TEST_TMPDIR})
function(cairn_test name)
  add_executable(${name} ${ARGN})
  target_precompile_headers(${name} REUSE_FROM cairn_test_pch)
  target_compile_options(${name} PRIVATE ${CAIRN_TEST_COMPILE_OPTIONS})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main cairn_warnings ${CAIRN_TEST_LIBS})
  # tests/ (common/) and sim's header-only crater fields (common/random_field.h).
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/sim/include)
  # Tests read bundled data (data/, docs/examples/) from the source tree they were built from.
  target_compile_definitions(${name} PRIVATE CAIRN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(name STREQUAL "cairnd_integration_test")
    # Its load tests (a flooding client, worker shares, deadlines) hold the heavy lock.
    set(load "CairndTest.AFloodingClientDoesNotStarveAnother:CairndTest.OneClientNeverHoldsEveryWorker:CairndTest.APathPastItsDeadlineAnswersTimeoutAndFreesTheWorker:CairndTest.TwoHeavyClientsLeaveAWorkerForLightQueries")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER ${load} PROPERTIES ${CAIRN_TEST_PROPERTIES}
                         RESOURCE_LOCK heavy COST 50)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER -${load} PROPERTIES ${CAIRN_TEST_PROPERTIES} COST 20)
  elseif(name MATCHES "hostile_integration")
    # HostileService compares a light client's p99 under load with its idle value: alone on the
    # machine (RUN_SERIAL), or the ratio measures whatever other tests run beside it (in one run
    # beside two other tests and a compile it read 9.6x; alone 0.9-1.6x).
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER -HostileService.* PROPERTIES ${CAIRN_TEST_PROPERTIES}
                         RESOURCE_LOCK heavy COST 100)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER HostileService.* PROPERTIES ${CAIRN_TEST_PROPERTIES}
                         RUN_SERIAL TRUE COST 100)
  elseif(name MATCHES "integration")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${CAIRN_TEST_PROPERTIES} COST 20)
  elseif(name MATCHES "^(track_simulation|world_model|arm_motion_planner|sharded_world|stewart_workspace)_test$")
    # The long unit tests (10-90 s under the sanitizers) start early, not last.
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${CAIRN_TEST_PROPERTIES} COST 30)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${CAIRN_TEST_PROPERTIES})
  endif()
endfunction()

# cairn_tests(<dir> <name>...): one cairn_test per <dir>/<name>_test.cc, linking CAIRN_TEST_LIBS.
function(cairn_tests dir)
  foreach(name ${ARGN})
    cairn_test(${name}_test ${dir}/${name}_test.cc)
  endforeach()
endfunction()

# cairn_script_test(<name> <script> <timeout> <lock> <args>...): a bash test of tests/integration/
# (77: skipped, e.g. no network namespaces here); <lock> `heavy` or `none`.
function(cairn_script_test name script timeout lock)
  add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/${script} ${ARGN})
  set_tests_properties(${name} PROPERTIES TIMEOUT ${timeout} SKIP_RETURN_CODE 77 COST 50)
  if(CAIRN_SANITIZE)  # scripts that scale their work down under the sanitizers read it
    set_tests_properties(${name} PROPERTIES ENVIRONMENT CAIRN_UNDER_SANITIZERS=1)
  endif()
  if(NOT lock STREQUAL "none")
    set_tests_properties(${name} PROPERTIES RESOURCE_LOCK ${lock})
  endif()
endfunction()

set(CAIRN_TEST_LIBS cairn::common)
cairn_tests(common quantile)

set(CAIRN_TEST_LIBS cairn::geometry)
cairn_tests(geometry polygon obstacle_growth stewart stewart_calibration stewart_workspace generalized_inverse
            serial_chain state_transfer singularity manipulability_map)

set(CAIRN_TEST_LIBS cairn::planning)
cairn_tests(planning obstacle_map visibility_graph sampling_planner ompl_visibility_graph path_follower interception
            null_space_avoidance arm_world arm_interception kdl_agreement arm_motion_planner dubins_state_space
            ompl_seeding)
target_link_libraries(arm_motion_planner_test PRIVATE ${OCTOMAP_LIBRARIES})
target_include_directories(arm_motion_planner_test SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
foreach(t ompl_visibility_graph_test dubins_state_space_test ompl_seeding_test)
  target_include_directories(${t} SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(${t} PRIVATE ${OMPL_LIBRARIES})
endforeach()
target_link_libraries(arm_world_test PRIVATE fcl)
target_link_libraries(kdl_agreement_test PRIVATE PkgConfig::KDL)

set(CAIRN_TEST_LIBS cairn::perception)
cairn_tests(perception ultrasonic_ring arc_length_filter motion_energy world_model point_cloud_filters ground_filter map_footprints
            bounded_file stereo bt_writer ray_keys map_display)
target_link_libraries(stereo_test PRIVATE cairn::render)
# The .bt stream is checked against OctoMap's own writer.
target_link_libraries(bt_writer_test PRIVATE ${OCTOMAP_LIBRARIES})
target_include_directories(bt_writer_test SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
# The ray caster and insertion key sets are internal (perception/src/detail) and checked against
# OctoMap's computeRayKeys and computeUpdate.
target_link_libraries(ray_keys_test PRIVATE ${OCTOMAP_LIBRARIES})
target_include_directories(ray_keys_test PRIVATE ${PROJECT_SOURCE_DIR}/perception/src)
target_include_directories(ray_keys_test SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})

# ROS 1 bags written by ROS's own writer (python3-rosbag) in the test; maps checked against
# OctoMap's graph2tree.
set(CAIRN_TEST_LIBS cairn::bags)
cairn_tests(bags ros1_bag mcap_bag tf_buffer)
target_link_libraries(ros1_bag_test PRIVATE cairn::world ${OCTOMAP_LIBRARIES})
target_include_directories(ros1_bag_test SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
# ROS 2 MCAP files written by Foxglove's npm writer (installed by the test); the MCAP and CDR
# readers are internal (bags/src).
target_include_directories(mcap_bag_test PRIVATE ${PROJECT_SOURCE_DIR}/bags/src)
target_include_directories(mcap_bag_test SYSTEM PRIVATE ${CAIRN_ROS1_INCLUDES})
foreach(t ros1_bag_test mcap_bag_test)
  target_compile_definitions(${t} PRIVATE CAIRN_PATH="$<TARGET_FILE:cairn>")
  add_dependencies(${t} cairn cairn-bags cairn-tools)
endforeach()

set(CAIRN_TEST_LIBS cairn::services)
cairn_tests(services json_codec path_handler stewart_json tracking_queries ginv_query arm_queries moving_obstacles
            work_budget map_service dds_config sharded_world message_limits idl_fields)
target_link_libraries(message_limits_test PRIVATE fastrtps fastcdr)
target_include_directories(json_codec_test PRIVATE ${PROJECT_SOURCE_DIR}/services/wire/src)  # the base64 codec
target_link_libraries(map_service_test PRIVATE z)  # zlib's crc32: an old-format log record, framed by hand
target_include_directories(dds_config_test PRIVATE ${PROJECT_SOURCE_DIR}/services/dds/src)
target_link_libraries(dds_config_test PRIVATE fastrtps)

set(CAIRN_TEST_LIBS cairn::render)
cairn_tests(render plot box_plot)
target_link_libraries(plot_test PRIVATE PkgConfig::CAIRO)

set(CAIRN_TEST_LIBS cairn::sim cairn::services)  # the sim tests read and write sensor logs
cairn_tests(sim simulation arm_simulation embree_scene track_simulation)
target_compile_definitions(embree_scene_test PRIVATE MAKE_WORLD_LOG_PATH="$<TARGET_FILE:make_world_log>")
add_dependencies(embree_scene_test make_world_log)

# Against a real cairnd (and the cairn CLI) over DDS on loopback.
set(CAIRN_TEST_LIBS cairn::services cairn::sim cairn::render cairn::testing)
cairn_tests(integration cairnd_integration examples_integration hostile_integration)
cairn_tests(services docs_queries)
foreach(t cairnd_integration_test examples_integration_test hostile_integration_test)
  target_compile_definitions(${t} PRIVATE CAIRND_PATH="$<TARGET_FILE:cairnd>" CAIRN_PATH="$<TARGET_FILE:cairn>")
  add_dependencies(${t} cairnd cairn)
endforeach()
target_include_directories(hostile_integration_test PRIVATE ${PROJECT_SOURCE_DIR})

# cairnd --ros2 against a ROS 2 node written with another DDS vendor: Cyclone DDS (C), its types
# generated by Cyclone's idlc from the same proto/ros2.idl.
enable_language(C)
find_package(CycloneDDS CONFIG REQUIRED)
idlc_generate(TARGET cairn_ros2_cyclone_types FILES ${PROJECT_SOURCE_DIR}/proto/ros2.idl)
add_executable(cyclone_ros2_client ros2/cyclone_ros2_client.c)
target_link_libraries(cyclone_ros2_client PRIVATE cairn_ros2_cyclone_types CycloneDDS::ddsc)
# ... and against one written directly on Fast DDS (ros2_fastdds: every map topic, LaserScan and
# Range, two cairnds on one domain), its types by fastddsgen from the same IDL.
cairn_tests(ros2 ros2_bridge ros2_fastdds)
foreach(t ros2_bridge_test ros2_fastdds_test)
  target_link_libraries(${t} PRIVATE ${OCTOMAP_LIBRARIES})
  target_include_directories(${t} SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
  target_compile_definitions(${t} PRIVATE CAIRND_PATH="$<TARGET_FILE:cairnd>" CAIRN_PATH="$<TARGET_FILE:cairn>"
                             CYCLONE_CLIENT="$<TARGET_FILE:cyclone_ros2_client>")
  add_dependencies(${t} cairnd cairn cairn-bags cyclone_ros2_client)
endforeach()
target_link_libraries(ros2_fastdds_test PRIVATE cairn_proto_ros2 cairn::dds cairn::ros2 fastrtps yaml-cpp)
set(CAIRN_TEST_LIBS cairn::ros2)
cairn_tests(ros2 ros2_params)

# cairn build-map --mpi under mpirun (1-4 ranks) against the one-process build, byte for byte.
find_program(MPIRUN mpirun REQUIRED)
foreach(case graph cloud log several tiles errors hosts)
  cairn_script_test(BuildMapMpi.${case} build_map_mpi_test.sh 600 heavy $<TARGET_FILE:cairn> ${PROJECT_SOURCE_DIR}
                    ${case})
endforeach()

# DDS Security end to end (cairn security init, --security), real cairnd and clients; `hosts` on
# network-namespace test hosts with a capture on their bridge. Then the discovery server across
# test hosts, and a sensor stream across test hosts under faults: 5 % loss each way, a 10 s link
# cut, slow links. (The loss case once failed 3 runs in 14 — a crater set left unanswered, cairnd's
# own republication replacing it in a one-sample reader history: docs/security.md.)
set(CAIRN_BINARIES $<TARGET_FILE:cairn> $<TARGET_FILE:cairnd> ${PROJECT_SOURCE_DIR})
foreach(case local refusals hosts peers)
  cairn_script_test(Security.${case} security_test.sh 300 none ${CAIRN_BINARIES} ${case})
endforeach()
# ... and a path client written with Cyclone DDS, its types by idlc from proto/cairn.idl, secured
# by Cyclone's own DDS Security plugins (Debian ships them beside libddsc) with the credentials
# `cairn security add` issues.
idlc_generate(TARGET cairn_proto_cyclone_types FILES ${PROJECT_SOURCE_DIR}/proto/cairn.idl)
add_executable(cyclone_path_client integration/cyclone_path_client.c)
target_link_libraries(cyclone_path_client PRIVATE cairn_proto_cyclone_types CycloneDDS::ddsc)
get_target_property(CAIRN_DDSC_LIBRARY CycloneDDS::ddsc IMPORTED_LOCATION_NONE)
if(NOT CAIRN_DDSC_LIBRARY)
  get_target_property(CAIRN_DDSC_LIBRARY CycloneDDS::ddsc LOCATION)
endif()
get_filename_component(CAIRN_DDSC_DIR ${CAIRN_DDSC_LIBRARY} DIRECTORY)
find_file(CYCLONE_SECURITY_AUTH libdds_security_auth.so PATHS ${CAIRN_DDSC_DIR} PATH_SUFFIXES libddsc0debian
          NO_DEFAULT_PATH REQUIRED)
get_filename_component(CYCLONE_SECURITY_DIR ${CYCLONE_SECURITY_AUTH} DIRECTORY)
cairn_script_test(Security.cyclone security_test.sh 300 none ${CAIRN_BINARIES} cyclone
                  $<TARGET_FILE:cyclone_path_client> ${CYCLONE_SECURITY_DIR})
# Operators kept apart: one operator's reader of another's reply topic, made with Fast DDS directly.
add_executable(fastdds_reader_probe integration/fastdds_reader_probe.cc)
target_link_libraries(fastdds_reader_probe PRIVATE cairn_proto)
target_include_directories(fastdds_reader_probe PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
cairn_script_test(Security.apart security_test.sh 300 none ${CAIRN_BINARIES} apart
                  $<TARGET_FILE:fastdds_reader_probe>)
# kill -9 and restarts timed by discovery announcements and leases: under the sanitizers, beside
# other tests, the long-lived client once waited past 30 s for the restarted cairnd.
cairn_script_test(Hosts.DiscoveryServer discovery_server_test.sh 300 heavy ${CAIRN_BINARIES})
# Every command of the README's tour, in order, as a user runs them.
cairn_script_test(Docs.ReadmeCommands readme_test.sh 600 heavy ${CAIRN_BINARIES})
# The same for docs/ros.md's bags and cairnd --ros2 recipes.
cairn_script_test(Docs.RosRecipes readme_test.sh 300 none ${CAIRN_BINARIES} docs/ros.md)
cairn_script_test(Hosts.TwoShards shards_test.sh 300 none ${CAIRN_BINARIES})
# ROS_LOCALHOST_ONLY / ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST on two test hosts: cairnd --ros2's
# map reaches a ROS 2 node (Cyclone DDS) on its own host and not one on the other.
cairn_script_test(Hosts.Ros2LocalhostOnly ros2_localhost_test.sh 300 none ${CAIRN_BINARIES}
                  $<TARGET_FILE:cyclone_ros2_client>)
foreach(case cut tbf tbf_short)  # mostly waiting (a 10 s cut, a 2 Mbit/s link): no lock
  cairn_script_test(Faults.${case} faults_test.sh 600 none ${CAIRN_BINARIES} ${case})
endforeach()
if(CAIRN_SANITIZE)
  set(CAIRN_LOSS_ROUNDS 5)  # 2,420 samples: the sanitizers make cairnd several times slower
else()
  set(CAIRN_LOSS_ROUNDS 21)  # 10,164 samples, as the issue asks
endif()
cairn_script_test(Faults.loss faults_test.sh 600 heavy ${CAIRN_BINARIES} loss ${CAIRN_LOSS_ROUNDS})
# cairnd under mixed load for 2 minutes (scripts/soak-service; an hour is its default, not in the
# suite): 8 query clients, a sensor stream, map queries, a client that comes and goes every second.
add_test(NAME Soak.service COMMAND ${PROJECT_SOURCE_DIR}/scripts/soak-service --minutes 2 --build ${CMAKE_BINARY_DIR})
set_tests_properties(Soak.service PROPERTIES TIMEOUT 300 RESOURCE_LOCK heavy COST 60)
if(CAIRN_SANITIZE)
  set_tests_properties(Soak.service PROPERTIES ENVIRONMENT CAIRN_UNDER_SANITIZERS=1)
endif()

# The tests that read the bundled runway's files (app/runway_files.h).
foreach(t docs_queries_test cairnd_integration_test hostile_integration_test simulation_test)
  target_link_libraries(${t} PRIVATE cairn_app_runway)
endforeach()
