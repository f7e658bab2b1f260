# Offline map building in one process: OctoMap and the sensor log, no DDS, PCL, MPI, OMPL or CGAL,
# so that the `cairn` front that runs it loads in milliseconds.
add_library(cairn_app_build_map STATIC build_map.cc tile_index.cc)
target_link_libraries(cairn_app_build_map PRIVATE cairn::world cairn_bags_messages CLI11::CLI11 nlohmann_json::nlohmann_json
  ${OCTOMAP_LIBRARIES} cairn_warnings)
target_include_directories(cairn_app_build_map SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
# build-map --mpi and map-merge (cairn-tools only).
add_library(cairn_app_build_map_bags STATIC build_map_bags.cc)
target_link_libraries(cairn_app_build_map_bags PRIVATE cairn_app_build_map cairn::world cairn::bags cairn::perception nlohmann_json::nlohmann_json cairn_warnings)

add_library(cairn_app_build_map_mpi STATIC build_map_mpi.cc)
target_link_libraries(cairn_app_build_map_mpi PRIVATE cairn_app_build_map cairn::world nlohmann_json::nlohmann_json
  ${OCTOMAP_LIBRARIES} MPI::MPI_CXX cairn_warnings)
target_include_directories(cairn_app_build_map_mpi SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})

# `cairn`: the front users type (cairn_front_main.cc). --as-needed: the static libraries it links
# name every shared library of their dependencies, but only those its objects call are loaded.
add_executable(cairn cairn_front_main.cc)
target_link_libraries(cairn PRIVATE cairn_app_build_map cairn::world CLI11::CLI11 cairn_warnings)
target_link_options(cairn PRIVATE "LINKER:--as-needed")
if(NOT CAIRN_SANITIZE)  # the sanitizers' runtimes want the shared libstdc++
  set_target_properties(cairn PROPERTIES CAIRN_STATIC_OCTOMAP ON)
  target_link_options(cairn PRIVATE -static-libstdc++ -static-libgcc)
endif()

# `cairn-bags`: the same front with the ROS bag readers (the front hands bag builds to it).
add_executable(cairn-bags cairn_front_main.cc)
target_compile_definitions(cairn-bags PRIVATE CAIRN_FRONT_READS_BAGS)
target_link_libraries(cairn-bags PRIVATE cairn_app_build_map_bags cairn_app_build_map cairn::world CLI11::CLI11 cairn_warnings)
target_link_options(cairn-bags PRIVATE "LINKER:--as-needed")
add_dependencies(cairn cairn-bags)  # a build or test of `cairn` has the program it hands bags to

# The other map commands (map-export, render --map, stereo, record/play) are a library of their
# own so that no target passes 2,500 lines; only cairn-tools links it.
add_library(cairn_app_maps STATIC map_commands.cc)
target_link_libraries(cairn_app_maps PRIVATE cairn_app_build_map cairn::bags cairn::services cairn::sim cairn::render
  nlohmann_json::nlohmann_json PkgConfig::CAIRO ${OCTOMAP_LIBRARIES} spdlog::spdlog cairn_warnings)
target_include_directories(cairn_app_maps SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})

# The bundled runway's files (used by the demo, the tools, tests and benchmarks).
add_library(cairn_app_runway STATIC runway_files.cc)
target_link_libraries(cairn_app_runway PUBLIC cairn::services cairn::sim PRIVATE nlohmann_json::nlohmann_json cairn_warnings)
target_include_directories(cairn_app_runway PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# The bench-planners spec reader, apart from the benchmark (OMPL, DDS) for its fuzz harness.
add_library(cairn_app_bench_spec STATIC bench_spec.cc)
target_link_libraries(cairn_app_bench_spec PUBLIC cairn::services cairn::sim PRIVATE nlohmann_json::nlohmann_json cairn_warnings)
target_include_directories(cairn_app_bench_spec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# `cairn-tools`: every command; `cairn` hands it all but the map builds.
add_executable(cairn-tools cairn_main.cc commands.cc security_commands.cc bench_planners.cc)
target_link_libraries(cairn-tools PRIVATE cairn_app_runway cairn_app_bench_spec cairn_app_maps cairn_app_build_map_mpi cairn_app_build_map_bags cairn_app_build_map cairn::services cairn::sim cairn::render
  CLI11::CLI11 spdlog::spdlog nlohmann_json::nlohmann_json PkgConfig::CAIRO ${OCTOMAP_LIBRARIES} cairn_warnings)
target_include_directories(cairn-tools SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS} ${OMPL_INCLUDE_DIRS})
target_link_libraries(cairn-tools PRIVATE ${OMPL_LIBRARIES})
# Whoever runs `cairn` needs both.
add_dependencies(cairn cairn-tools)
# cairnd serves queries: neither the simulators (Embree) nor the pictures (cairo) are linked.
add_executable(cairnd cairnd_main.cc)
# `--version` of both programs.
target_compile_definitions(cairn-tools PRIVATE CAIRN_VERSION="${PROJECT_VERSION}")
target_compile_definitions(cairnd PRIVATE CAIRN_VERSION="${PROJECT_VERSION}")
target_link_libraries(cairnd PRIVATE cairn::services cairn::ros2 CLI11::CLI11 spdlog::spdlog cairn_warnings)
