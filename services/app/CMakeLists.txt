add_executable(cairn cairn_main.cc commands.cc map_commands.cc build_map_mpi.cc security_commands.cc bench_planners.cc)
target_link_libraries(cairn PRIVATE cairn::services cairn::sim cairn::render CLI11::CLI11 spdlog::spdlog
  nlohmann_json::nlohmann_json PkgConfig::CAIRO ${OCTOMAP_LIBRARIES} cairn_warnings)
target_include_directories(cairn SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS} ${OMPL_INCLUDE_DIRS})
target_link_libraries(cairn PRIVATE ${OMPL_LIBRARIES} MPI::MPI_CXX)
# cairnd serves queries: neither the simulators (Embree) nor the pictures (cairo) are linked.
add_executable(cairnd cairnd_main.cc)
target_link_libraries(cairnd PRIVATE cairn::services CLI11::CLI11 spdlog::spdlog cairn_warnings)
