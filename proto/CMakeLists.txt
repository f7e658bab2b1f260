# Types are generated from IDL at build time by fastddsgen (Debian package `fastddsgen`).
set(CAIRN_IDL ${CMAKE_CURRENT_SOURCE_DIR}/cairn.idl)
set(GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen/cairn/proto)
set(GEN_SOURCES ${GEN_DIR}/cairn.cxx ${GEN_DIR}/cairnPubSubTypes.cxx)
add_custom_command(
  OUTPUT ${GEN_SOURCES} ${GEN_DIR}/cairn.h ${GEN_DIR}/cairnPubSubTypes.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${GEN_DIR}
  COMMAND ${FASTDDSGEN} -replace -d ${GEN_DIR} ${CAIRN_IDL}
  DEPENDS ${CAIRN_IDL}
  COMMENT "fastddsgen cairn.idl"
  VERBATIM)
add_library(cairn_proto STATIC ${GEN_SOURCES})
target_include_directories(cairn_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/gen)
target_link_libraries(cairn_proto PUBLIC fastcdr fastrtps)
set_target_properties(cairn_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)

# ROS 2's message types with ROS 2's DDS names (ros2.idl): cairnd's ROS 2 bridge.
set(ROS2_IDL ${CMAKE_CURRENT_SOURCE_DIR}/ros2.idl)
set(ROS2_SOURCES ${GEN_DIR}/ros2.cxx ${GEN_DIR}/ros2PubSubTypes.cxx)
add_custom_command(
  OUTPUT ${ROS2_SOURCES} ${GEN_DIR}/ros2.h ${GEN_DIR}/ros2PubSubTypes.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${GEN_DIR}
  COMMAND ${FASTDDSGEN} -replace -d ${GEN_DIR} ${ROS2_IDL}
  DEPENDS ${ROS2_IDL}
  COMMENT "fastddsgen ros2.idl"
  VERBATIM)
add_library(cairn_proto_ros2 STATIC ${ROS2_SOURCES})
target_include_directories(cairn_proto_ros2 PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/gen)
target_link_libraries(cairn_proto_ros2 PUBLIC fastcdr fastrtps)
set_target_properties(cairn_proto_ros2 PROPERTIES POSITION_INDEPENDENT_CODE ON)
