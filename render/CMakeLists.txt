# Pictures (cairo PNG/SVG) and image files: the CLI's output, never linked by cairnd.
add_library(cairn_render
  src/plot.cc
  src/scene_render.cc
  src/image_io.cc
  src/platform_render.cc
  src/workspace_render.cc
  src/dexterity_map_render.cc
)
add_library(cairn::render ALIAS cairn_render)
target_include_directories(cairn_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(cairn_render SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(cairn_render PUBLIC cairn::planning cairn::perception
  PRIVATE PkgConfig::CAIRO ${OCTOMAP_LIBRARIES} cairn_warnings)
