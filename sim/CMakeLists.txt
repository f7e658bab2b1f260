# Simulators (vehicle drive, arm among obstacles, two-camera track), the Embree scene that
# renders simulated sensors, and the runway generator: the CLI's and tools' side, not cairnd's.
add_library(cairn_sim
  src/simulation.cc
  src/arm_simulation.cc
  src/track_simulation.cc
  src/embree_scene.cc
  src/runway.cc
)
add_library(cairn::sim ALIAS cairn_sim)
target_include_directories(cairn_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cairn_sim PUBLIC cairn::world cairn::render
  PRIVATE embree PkgConfig::CAIRO nlohmann_json::nlohmann_json cairn_warnings)
