# Pictures (cairo PNG/SVG) and image files: the CLI's output, never linked by cairnd.
cairn_module(cairn_render ALIAS render
  SOURCES src/plot.cc src/scene_render.cc src/image_io.cc src/platform_render.cc src/workspace_render.cc
          src/dexterity_map_render.cc src/box_plot.cc
  PUBLIC cairn::planning cairn::perception
  PRIVATE PkgConfig::CAIRO ${OCTOMAP_LIBRARIES}
  SYSTEM_INCLUDES ${OCTOMAP_INCLUDE_DIRS})
