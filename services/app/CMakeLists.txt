# The map commands (build-map, MPI build, map-merge, export, render-map, stereo, record/play) are a
# library of their own so that no target passes 2,500 lines; only the cairn executable links it.
add_library(cairn_app_maps STATIC map_commands.cc build_map_mpi.cc)
target_link_libraries(cairn_app_maps PRIVATE cairn::services cairn::sim cairn::render nlohmann_json::nlohmann_json
  PkgConfig::CAIRO ${OCTOMAP_LIBRARIES} MPI::MPI_CXX spdlog::spdlog cairn_warnings)
target_include_directories(cairn_app_maps SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})

add_executable(cairn cairn_main.cc commands.cc security_commands.cc bench_planners.cc)
target_link_libraries(cairn PRIVATE cairn_app_maps cairn::services cairn::sim cairn::render CLI11::CLI11
  spdlog::spdlog nlohmann_json::nlohmann_json PkgConfig::CAIRO ${OCTOMAP_LIBRARIES} cairn_warnings)
target_include_directories(cairn SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS} ${OMPL_INCLUDE_DIRS})
target_link_libraries(cairn PRIVATE ${OMPL_LIBRARIES})
# cairnd serves queries: neither the simulators (Embree) nor the pictures (cairo) are linked.
add_executable(cairnd cairnd_main.cc)
target_link_libraries(cairnd PRIVATE cairn::services CLI11::CLI11 spdlog::spdlog cairn_warnings)
