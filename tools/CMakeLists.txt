add_executable(make_runway make_runway.cc)
target_link_libraries(make_runway PRIVATE cairn::sim cairn_app_runway CLI11::CLI11 cairn_warnings)
add_executable(make_stewart_campaign make_stewart_campaign.cc)
target_link_libraries(make_stewart_campaign PRIVATE cairn::geometry CLI11::CLI11
  nlohmann_json::nlohmann_json cairn_warnings)
add_executable(make_world_log make_world_log.cc)
target_link_libraries(make_world_log PRIVATE cairn::sim cairn::services CLI11::CLI11 cairn_warnings)
# The embedded hostile run (issue "Hostile input"): variants through `cairn query` processes.
add_executable(hostile_run hostile_run.cc)
target_link_libraries(hostile_run PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json cairn_warnings)
target_include_directories(hostile_run PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(hostile_run cairn)
