find_package(octomap REQUIRED)
find_package(embree 3 REQUIRED)
add_library(cairn_services
  src/json_codec.cc
  src/world.cc
  src/path_handler.cc
  src/dds_config.cc
  src/dds_server.cc
  src/dds_client.cc
  src/detail/dds_common.cc
  src/detail/dds_stewart.cc
  src/detail/dds_tracking.cc
  src/simulation.cc
  src/render.cc
  src/runway.cc
  src/stewart_handler.cc
  src/stewart_json.cc
  src/workspace_output.cc
  src/platform_render.cc
  src/tracking_queries.cc
  src/track_simulation.cc
  src/tracker.cc
  src/ginv_query.cc
  src/arm_queries.cc
  src/arm_json.cc
  src/arm_simulation.cc
  src/arm_map_output.cc
  src/moving_obstacles.cc
  src/sensor_log.cc
  src/map_service.cc
  src/map_query.cc
  src/image_io.cc
  src/embree_scene.cc
  src/detail/dds_map.cc
  src/detail/dds_arm.cc
)
add_library(cairn::services ALIAS cairn_services)
target_include_directories(cairn_services
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(cairn_services
  PUBLIC cairn::planning cairn::perception
  PRIVATE cairn_proto embree ${OCTOMAP_LIBRARIES} nlohmann_json::nlohmann_json spdlog::spdlog PkgConfig::CAIRO cairn_warnings)

add_executable(cairn app/cairn_main.cc app/commands.cc app/map_commands.cc)
target_link_libraries(cairn PRIVATE cairn::services CLI11::CLI11 spdlog::spdlog
  nlohmann_json::nlohmann_json PkgConfig::CAIRO cairn_warnings)
add_executable(cairnd app/cairnd_main.cc)
target_link_libraries(cairnd PRIVATE cairn::services CLI11::CLI11 spdlog::spdlog cairn_warnings)
