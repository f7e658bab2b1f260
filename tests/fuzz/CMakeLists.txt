# libFuzzer harnesses (clang only; configured with -DCAIRN_FUZZ=ON, which also builds every library
# with -fsanitize=fuzzer-no-link). scripts/fuzz builds and runs them; tests/fuzz/corpus/ holds the
# seed inputs and every input that once found a bug (regression inputs).
function(cairn_fuzzer name)
  add_executable(${name} ${name}.cc)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${name} PRIVATE ${ARGN} cairn_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

cairn_fuzzer(query_json_fuzzer cairn::services nlohmann_json::nlohmann_json)
cairn_fuzzer(query_idl_fuzzer cairn::services cairn_wire_idl)
cairn_fuzzer(sensor_sample_fuzzer cairn::services cairn_wire_idl)
cairn_fuzzer(file_reader_fuzzer cairn::services)
# Region tables, DDS configs, tiles indexes, bench specs, security folders (the programs' readers).
cairn_fuzzer(documents_fuzzer cairn::services cairn_app_bench_spec cairn_app_build_map)
target_include_directories(documents_fuzzer PRIVATE ${PROJECT_SOURCE_DIR}/app)
# PointCloud2 layouts and LaserScans (bags/; the ROS 1 reader itself runs in a child process).
cairn_fuzzer(sensor_messages_fuzzer cairn_bags_messages)
# ROS 2 bags: Cairn's own MCAP reader and CDR decoding (bags/src).
cairn_fuzzer(ros2_bag_fuzzer cairn::bags)
target_include_directories(ros2_bag_fuzzer PRIVATE ${PROJECT_SOURCE_DIR}/bags/src)
target_include_directories(ros2_bag_fuzzer SYSTEM PRIVATE ${CAIRN_ROS1_INCLUDES})

# Not a fuzzer: writes the seed corpora (scripts/fuzz --seeds).
add_executable(make_fuzz_seeds make_fuzz_seeds.cc)
target_include_directories(make_fuzz_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_include_directories(make_fuzz_seeds SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(make_fuzz_seeds PRIVATE cairn::services cairn_wire_idl nlohmann_json::nlohmann_json ${OCTOMAP_LIBRARIES} cairn_warnings)

# Replaying the committed corpus (seeds + every input that once found a bug) is a test: ctest in
# build-san fails if any regression input crashes again.
foreach(h query_json query_idl sensor_sample file_reader documents sensor_messages ros2_bag)
  add_test(NAME fuzz_corpus_${h}
    COMMAND ${h}_fuzzer -runs=0 -timeout=60 -rss_limit_mb=2048 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${h})
endforeach()
