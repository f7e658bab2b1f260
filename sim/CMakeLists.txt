# Simulators (vehicle drive, arm among obstacles, two-camera track), the Embree scene that
# renders simulated sensors, and the runway generator: the CLI's and tools' side, not cairnd's.
cairn_module(cairn_sim ALIAS sim
  SOURCES src/simulation.cc src/arm_simulation.cc src/track_simulation.cc src/embree_scene.cc src/runway.cc
  PUBLIC cairn::planning cairn::perception cairn::render
  PRIVATE embree PkgConfig::CAIRO nlohmann_json::nlohmann_json)
