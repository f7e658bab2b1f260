# cairn_module(<target> [ALIAS <name>] [INCLUDE <dir>] [SRC_INCLUDE <dir>] SOURCES <file>...
#              [PUBLIC <lib>...] [PRIVATE <lib>...] [SYSTEM_INCLUDES <dir>...])
# One of Cairn's libraries: public headers in <dir> (default include/, relative to this
# CMakeLists), internal headers in SRC_INCLUDE, cairn::<name> as its alias, the warning flags
# private. SYSTEM_INCLUDES are third-party headers used by the sources only (OctoMap, PCL, OMPL).
function(cairn_module target)
  cmake_parse_arguments(M "" "ALIAS;INCLUDE;SRC_INCLUDE" "SOURCES;PUBLIC;PRIVATE;SYSTEM_INCLUDES" ${ARGN})
  add_library(${target} ${M_SOURCES})
  if(M_ALIAS)
    add_library(cairn::${M_ALIAS} ALIAS ${target})
  endif()
  if(NOT M_INCLUDE)
    set(M_INCLUDE include)
  endif()
  target_include_directories(${target} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/${M_INCLUDE})
  if(M_SRC_INCLUDE)
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/${M_SRC_INCLUDE})
  endif()
  if(M_SYSTEM_INCLUDES)
    target_include_directories(${target} SYSTEM PRIVATE ${M_SYSTEM_INCLUDES})
  endif()
  target_link_libraries(${target} PUBLIC ${M_PUBLIC} PRIVATE ${M_PRIVATE} cairn_warnings)
endfunction()
