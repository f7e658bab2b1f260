cmake_minimum_required(VERSION 3.22)
project(cairn VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CAIRN_WERROR "Treat warnings as errors" OFF)
option(CAIRN_SANITIZE "Build with ASan+UBSan" OFF)
option(CAIRN_FUZZ "Also build the libFuzzer harnesses (clang; every library gets -fsanitize=fuzzer-no-link)" OFF)
option(CAIRN_BUILD_TESTS "Build tests" ON)
option(CAIRN_BUILD_BENCH "Build benchmarks" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  # The tests' precompiled header (tests/CMakeLists.txt) is cacheable only with this sloppiness.
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_SLOPPINESS=pch_defines,time_macros
      ${CCACHE_PROGRAM})
endif()

# LLVM's linker links a test executable against the static modules three times faster than
# GNU ld (0.55 vs 1.84 s for cairnd_integration_test); about a hundred links per build tree.
find_program(CAIRN_LLD ld.lld)
if(CAIRN_LLD)
  add_link_options(-fuse-ld=lld)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

add_library(cairn_warnings INTERFACE)
target_compile_options(cairn_warnings INTERFACE -Wall -Wextra)
if(CAIRN_WERROR)
  target_compile_options(cairn_warnings INTERFACE -Werror)
endif()
if(CAIRN_SANITIZE)
  # Three UBSan checks are off: object-size (ASan's redzones catch the same out-of-bounds
  # accesses), null (a null dereference faults, and ASan reports it with its stack) and alignment.
  # What that gives up: a reference bound to null or a member call through null that never
  # touches the object, and misaligned scalar loads (x86-64 does not fault on them; Eigen's
  # aligned vector loads still fault). They are the costly checks in Eigen-heavy code:
  # stewart_fk.cc compiles in 24 s instead of 43 s (clang 14, with libFuzzer's coverage; README,
  # "The test command's own cost"). Everything else in -fsanitize=undefined stays on.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=object-size,alignment,null
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # Eigen switches to its own over-allocating aligned malloc when it sees __SANITIZE_ADDRESS__,
  # but Debian's libpcl was built without ASan (plain glibc malloc): PCL clouds allocated on one
  # side and freed on the other then hit the wrong free(). Every TU must agree (Eigen's inline
  # allocator functions are shared across the program), so the choice is made globally.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
if(CAIRN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT CAIRN_SANITIZE)
    message(FATAL_ERROR "CAIRN_FUZZ needs clang (CXX=clang++) and CAIRN_SANITIZE=ON")
  endif()
  # Coverage instrumentation in every library, so the fuzzers see inside the handlers.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Every package is found once, here; modules link imported targets (PUBLIC where a public header
# includes the package).
find_package(Threads REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(fcl REQUIRED)
find_package(ompl REQUIRED)  # omplConfig.cmake: OMPL_INCLUDE_DIRS, OMPL_LIBRARIES
find_package(octomap REQUIRED)
# OctoMap for every target through one interface target: shared, except for an executable that
# sets CAIRN_STATIC_OCTOMAP (the map-building `cairn` front, which also links libstdc++
# statically: a map build is timed as a whole process, and loading and relocating shared
# libraries is a good part of a small one). $<TARGET_PROPERTY:...> in a usage requirement is
# read off the target being linked.
add_library(cairn_octomap INTERFACE)
target_include_directories(cairn_octomap SYSTEM INTERFACE ${OCTOMAP_INCLUDE_DIRS})
set(cairn_static_octomap "$<BOOL:$<TARGET_PROPERTY:CAIRN_STATIC_OCTOMAP>>")
foreach(lib octomap octomath)
  target_link_libraries(cairn_octomap INTERFACE
    "$<IF:${cairn_static_octomap},${OCTOMAP_LIBRARY_DIRS}/lib${lib}.a,${OCTOMAP_LIBRARY_DIRS}/lib${lib}.so>")
endforeach()
set(OCTOMAP_LIBRARIES cairn_octomap)
# FCL's target links OctoMap's imported (shared) target itself: through ours instead, so that the
# front's static OctoMap is the only one on its link line.
get_target_property(cairn_fcl_links fcl INTERFACE_LINK_LIBRARIES)
list(TRANSFORM cairn_fcl_links REPLACE "^octomap$" cairn_octomap)
set_target_properties(fcl PROPERTIES INTERFACE_LINK_LIBRARIES "${cairn_fcl_links}")
find_package(embree 3 REQUIRED)
# Only the components used: io and visualization would drag in VTK (and MPI).
find_package(PCL 1.13 REQUIRED COMPONENTS common filters sample_consensus)
# PCL's segmentation component drags in features -> 2d -> VTK (the trap above): its library is
# linked by name instead (at run time it needs no VTK: ldd shows none).
find_library(PCL_SEGMENTATION_LIBRARY pcl_segmentation REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(OpenSSL REQUIRED)  # DDS Security files: checked before Fast DDS loads them
find_package(MPI REQUIRED COMPONENTS CXX)  # cairn build-map --mpi (OpenMPI)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac)
pkg_check_modules(KDL REQUIRED IMPORTED_TARGET orocos-kdl)
find_program(FASTDDSGEN fastddsgen REQUIRED)

# Dependencies point one way (scripts/check_layers checks the includes):
#   geometry <- perception, planning <- render, services/wire <- services/world
#   <- services/queries <- services/dds; sim (simulators, Embree) and render (cairo) sit beside
#   the service: cairnd links neither.
include(GNUInstallDirs)
# The libraries below services/dds are also linked into libcairn_client.so (installed): position
# independent. Executables, tests and benchmarks are not.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
include(cmake/CairnModule.cmake)
add_subdirectory(common)
add_subdirectory(geometry)
add_subdirectory(perception)
add_subdirectory(bags)
add_subdirectory(planning)
add_subdirectory(render)
add_subdirectory(proto)
add_subdirectory(services)
set(CMAKE_POSITION_INDEPENDENT_CODE OFF)
add_subdirectory(sim)
add_subdirectory(app)
add_subdirectory(tools)

# `cmake --install build --prefix P`: the binaries, the client library and its headers, the IDL,
# the bundled data, and P/lib/cmake/Cairn (find_package(Cairn) -> Cairn::client, Cairn::testing).
install(TARGETS cairn cairn-bags cairn-tools cairnd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS cairn_client EXPORT CairnTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(dir common/include geometry/include perception/include planning/include services/wire/include
        services/world/include services/queries/include services/dds/include services/testing/include)
  install(DIRECTORY ${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} PATTERN detail EXCLUDE)
endforeach()
install(FILES proto/cairn.idl DESTINATION ${CMAKE_INSTALL_DATADIR}/cairn/idl)
# The bundled data and the documented example requests, so that the README's commands work
# from an install too (data/external keeps its sources and licences beside the files).
install(DIRECTORY data/runway data/world data/stewart data/external DESTINATION ${CMAKE_INSTALL_DATADIR}/cairn/data)
install(DIRECTORY docs/examples DESTINATION ${CMAKE_INSTALL_DATADIR}/cairn)
install(EXPORT CairnTargets NAMESPACE Cairn:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Cairn)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/CairnConfig.cmake.in ${CMAKE_BINARY_DIR}/CairnConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Cairn PATH_VARS CMAKE_INSTALL_BINDIR CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/CairnConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/CairnConfig.cmake ${CMAKE_BINARY_DIR}/CairnConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Cairn)

if(CAIRN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
  add_test(NAME layering COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_layers)
  add_test(NAME target_sizes COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_target_sizes)
  # Installs into a temporary prefix and builds examples/consumer against it (not under the
  # sanitizers: an uninstrumented consumer cannot load an ASan-built libcairn_client.so).
  if(NOT CAIRN_SANITIZE)
    add_test(NAME consumer_builds_against_the_installed_cairn
             COMMAND ${PROJECT_SOURCE_DIR}/scripts/test_consumer ${CMAKE_BINARY_DIR})
    set_tests_properties(consumer_builds_against_the_installed_cairn PROPERTIES TIMEOUT 600)
  endif()
endif()
if(CAIRN_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(CAIRN_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  find_package(OpenCV REQUIRED COMPONENTS core calib3d)
  add_subdirectory(bench)
endif()
