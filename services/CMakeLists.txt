# The service, in four targets whose names say what they hold (dependencies point down the list):
#   wire     messages, status, JSON forms, the query registry (+ wire_idl: the IDL forms)
#   world    world state, map service, sensor log, tracker, data paths
#   queries  one handler per query (no Fast DDS, no JSON)
#   dds      Fast DDS server, client and configuration
# cairn and cairnd (app/) are added from the top level, after sim/.

cairn_module(cairn_wire ALIAS wire INCLUDE wire/include SRC_INCLUDE wire/src
  SOURCES wire/src/sensor_samples.cc wire/src/path_json.cc wire/src/stewart_json.cc
          wire/src/tracking_json.cc wire/src/arm_json.cc wire/src/map_json.cc wire/src/fields_json.cc
  PUBLIC cairn::planning cairn::perception
  PRIVATE cairn_bags_messages nlohmann_json::nlohmann_json OpenSSL::Crypto)

# The IDL forms (fastddsgen types <-> messages), a room of wire with its own target: only the DDS
# side and tests link it.
add_library(cairn_wire_idl
  wire/src/path_idl.cc
  wire/src/stewart_idl.cc
  wire/src/arm_idl.cc
  wire/src/map_idl.cc
)
target_link_libraries(cairn_wire_idl PUBLIC cairn_wire cairn_proto PRIVATE cairn_warnings)

cairn_module(cairn_world ALIAS world INCLUDE world/include
  SOURCES world/src/world.cc world/src/map_service.cc world/src/sensor_log.cc world/src/tracker.cc
          world/src/data_paths.cc world/src/regions.cc world/src/log_build.cc
  PUBLIC cairn::wire
  PRIVATE spdlog::spdlog nlohmann_json::nlohmann_json)

cairn_module(cairn_queries ALIAS queries INCLUDE queries/include
  SOURCES queries/src/query_context.cc queries/src/path_queries.cc queries/src/stewart_queries.cc
          queries/src/tracking_queries.cc queries/src/arm_queries.cc queries/src/ginv_queries.cc
          queries/src/map_queries.cc queries/src/sharded_map_query.cc
  PUBLIC cairn::world)

# DDS in three parts (each under scripts/check_target_sizes' limit): the transport both ends
# share (configuration, security, participants, reply routes), cairnd's server, and the client.
# cairn::dds is the client and links the other two, so a program that links it has all of DDS.
set(CAIRN_DDS_PRIVATE cairn_proto fastrtps nlohmann_json::nlohmann_json spdlog::spdlog OpenSSL::Crypto)
cairn_module(cairn_dds_transport ALIAS dds_transport INCLUDE dds/include SRC_INCLUDE dds/src
  SOURCES dds/src/dds_config.cc dds/src/dds_security.cc dds/src/detail/participant.cc dds/src/detail/reply_routes.cc
  PUBLIC cairn::queries cairn_wire_idl
  PRIVATE ${CAIRN_DDS_PRIVATE})
cairn_module(cairn_dds_server ALIAS dds_server INCLUDE dds/include SRC_INCLUDE dds/src
  SOURCES dds/src/dds_server.cc
  PUBLIC cairn::dds_transport
  PRIVATE ${CAIRN_DDS_PRIVATE})
cairn_module(cairn_dds ALIAS dds INCLUDE dds/include SRC_INCLUDE dds/src
  SOURCES dds/src/dds_client.cc dds/src/sharded_client.cc
  PUBLIC cairn::dds_server cairn::dds_transport
  PRIVATE ${CAIRN_DDS_PRIVATE})

# Everything the service offers, for the CLI, tests and benchmarks.
add_library(cairn_services INTERFACE)
add_library(cairn::services ALIAS cairn_services)
target_link_libraries(cairn_services INTERFACE cairn::dds)

# A test helper (cairn::testing::CairndProcess, cairn::testing::Server), header-only.
add_library(cairn_testing INTERFACE)
add_library(cairn::testing ALIAS cairn_testing)
target_include_directories(cairn_testing INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/testing/include>)
target_link_libraries(cairn_testing INTERFACE cairn::dds)

# The client library for other people's programs (installed; find_package(Cairn) -> Cairn::client):
# Cairn's static libraries linked whole into one shared library, so its users need only Eigen
# and nlohmann_json's headers, not Fast DDS, OctoMap, CGAL, OMPL or FCL.
add_library(cairn_client SHARED dds/src/client_library.cc)
set_target_properties(cairn_client PROPERTIES EXPORT_NAME client OUTPUT_NAME cairn_client
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
# Whole archives first (every object, so the client's users can call any public function), then
# the same libraries again as usual for their own dependencies. (CMake's WHOLE_ARCHIVE feature
# refuses a library that also appears transitively.)
set(CAIRN_CLIENT_WHOLE cairn_dds cairn_dds_server cairn_dds_transport cairn_queries cairn_world cairn_wire cairn_wire_idl cairn_planning cairn_geometry_core)
set(whole)
foreach(lib ${CAIRN_CLIENT_WHOLE})
  list(APPEND whole $<TARGET_FILE:${lib}>)
endforeach()
target_link_options(cairn_client PRIVATE "LINKER:--whole-archive" ${whole} "LINKER:--no-whole-archive")
target_link_libraries(cairn_client PRIVATE ${CAIRN_CLIENT_WHOLE} cairn_warnings)
target_link_libraries(cairn_client INTERFACE Eigen3::Eigen nlohmann_json::nlohmann_json)
target_include_directories(cairn_client INTERFACE
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

# cairnd on ROS 2's topics (ros2_bridge.h): ROS 2's types (proto/ros2.idl) on Fast DDS, clouds
# placed by the bags' TF buffer.
cairn_module(cairn_ros2 ALIAS ros2 INCLUDE ros2/include SRC_INCLUDE dds/src
  SOURCES ros2/src/ros2_bridge.cc ros2/src/ros2_map_messages.cc ros2/src/ros2_params.cc
  PUBLIC cairn::dds
  PRIVATE cairn::bags cairn_proto_ros2 fastrtps spdlog::spdlog yaml-cpp)
