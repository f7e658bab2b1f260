# Types are generated from IDL at build time by fastddsgen (Debian package `fastddsgen`).
set(GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen/cairn/proto)

# cairn_idl_library(<target> <name>): <name>.idl -> gen/cairn/proto/<name>{.h,PubSubTypes.h} and
# the static library <target> holding their sources.
function(cairn_idl_library target name)
  set(idl ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl)
  set(sources ${GEN_DIR}/${name}.cxx ${GEN_DIR}/${name}PubSubTypes.cxx)
  add_custom_command(
    OUTPUT ${sources} ${GEN_DIR}/${name}.h ${GEN_DIR}/${name}PubSubTypes.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${GEN_DIR}
    COMMAND ${FASTDDSGEN} -replace -d ${GEN_DIR} ${idl}
    DEPENDS ${idl}
    COMMENT "fastddsgen ${name}.idl"
    VERBATIM)
  add_library(${target} STATIC ${sources})
  target_include_directories(${target} PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/gen)
  target_link_libraries(${target} PUBLIC fastcdr fastrtps)
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# Cairn's own request/reply and world-state types.
cairn_idl_library(cairn_proto cairn)
# ROS 2's message types with ROS 2's DDS names (ros2.idl): cairnd's ROS 2 bridge.
cairn_idl_library(cairn_proto_ros2 ros2)
