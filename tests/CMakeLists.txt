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

# cairn_tests(<dir> <name>...): one cairn_test per <dir>/<name>_test.cc, linking CAIRN_TEST_LIBS.
function(cairn_tests dir)
  foreach(name ${ARGN})
    cairn_test(${name}_test ${dir}/${name}_test.cc)
  endforeach()
endfunction()

# cairn_script_test(<name> <script> <timeout> <lock> <args>...): a bash test of tests/integration/
# (77: skipped, e.g. no network namespaces here).
function(cairn_script_test name script timeout lock)
  add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/${script} ${ARGN})
  set_tests_properties(${name} PROPERTIES TIMEOUT ${timeout} RESOURCE_LOCK ${lock} SKIP_RETURN_CODE 77)
endfunction()

set(CAIRN_TEST_LIBS cairn::geometry)
cairn_tests(geometry polygon obstacle_growth stewart stewart_calibration stewart_workspace generalized_inverse
            serial_chain state_transfer singularity manipulability_map)

set(CAIRN_TEST_LIBS cairn::planning)
cairn_tests(planning obstacle_map visibility_graph sampling_planner ompl_visibility_graph path_follower interception
            null_space_avoidance arm_world arm_interception kdl_agreement arm_motion_planner dubins_state_space)
target_link_libraries(arm_motion_planner_test PRIVATE ${OCTOMAP_LIBRARIES})
target_include_directories(arm_motion_planner_test SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
foreach(t ompl_visibility_graph_test dubins_state_space_test)
  target_include_directories(${t} SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(${t} PRIVATE ${OMPL_LIBRARIES})
endforeach()
target_link_libraries(arm_world_test PRIVATE fcl)
target_link_libraries(kdl_agreement_test PRIVATE PkgConfig::KDL)

set(CAIRN_TEST_LIBS cairn::perception)
cairn_tests(perception ultrasonic_ring arc_length_filter motion_energy world_model point_cloud_filters map_footprints
            bounded_file stereo bt_writer)
target_link_libraries(stereo_test PRIVATE cairn::render)
# The .bt stream is checked against OctoMap's own writer.
target_link_libraries(bt_writer_test PRIVATE ${OCTOMAP_LIBRARIES})
target_include_directories(bt_writer_test SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})

set(CAIRN_TEST_LIBS cairn::services)
cairn_tests(services json_codec path_handler stewart_json tracking_queries ginv_query arm_queries moving_obstacles
            work_budget map_service dds_config sharded_world)
target_include_directories(dds_config_test PRIVATE ${PROJECT_SOURCE_DIR}/services/dds/src)
target_link_libraries(dds_config_test PRIVATE fastrtps)

set(CAIRN_TEST_LIBS cairn::render)
cairn_tests(render plot box_plot)
target_link_libraries(plot_test PRIVATE PkgConfig::CAIRO)

set(CAIRN_TEST_LIBS cairn::sim)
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

# cairn build-map --mpi under mpirun (1-4 ranks) against the one-process build, byte for byte.
find_program(MPIRUN mpirun REQUIRED)
foreach(case graph cloud log several tiles errors hosts)
  cairn_script_test(BuildMapMpi.${case} build_map_mpi_test.sh 600 mpi_ranks $<TARGET_FILE:cairn> ${PROJECT_SOURCE_DIR}
                    ${case})
endforeach()

# DDS Security end to end (cairn security init, --security), real cairnd and clients; `hosts` on
# network-namespace test hosts with a capture on their bridge. Then the discovery server across
# test hosts, and a sensor stream across test hosts under faults: 5 % loss each way, a 10 s link
# cut, slow links. (The loss case once failed 3 runs in 14 — a crater set left unanswered, cairnd's
# own republication replacing it in a one-sample reader history: docs/security.md.)
set(CAIRN_BINARIES $<TARGET_FILE:cairn> $<TARGET_FILE:cairnd> ${PROJECT_SOURCE_DIR})
foreach(case local refusals hosts peers)
  cairn_script_test(Security.${case} security_test.sh 300 dds_loopback ${CAIRN_BINARIES} ${case})
endforeach()
cairn_script_test(Hosts.DiscoveryServer discovery_server_test.sh 300 dds_loopback ${CAIRN_BINARIES})
cairn_script_test(Hosts.TwoShards shards_test.sh 300 dds_loopback ${CAIRN_BINARIES})
foreach(case cut tbf tbf_short)
  cairn_script_test(Faults.${case} faults_test.sh 600 dds_loopback ${CAIRN_BINARIES} ${case})
endforeach()
if(CAIRN_SANITIZE)
  set(CAIRN_LOSS_ROUNDS 5)  # 2,420 samples: the sanitizers make cairnd several times slower
else()
  set(CAIRN_LOSS_ROUNDS 21)  # 10,164 samples, as the issue asks
endif()
cairn_script_test(Faults.loss faults_test.sh 600 dds_loopback ${CAIRN_BINARIES} loss ${CAIRN_LOSS_ROUNDS})
