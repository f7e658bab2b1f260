# Three sub-targets (Drake's habit of splitting big components), one include tree:
#   core     polygons and their validation, CGAL union and growth (the one CGAL TU)
#   stewart  Stewart platforms: kinematics, constraints (FCL), forward kinematics, workspace,
#            calibration (1A/2, 1A/3, 2C/2)
#   arms     serial chains, presets, IK, generalized inverses, state transfer, singularities
#            (GiNaC TU), dexterity maps (1B/1, 2B/1, 2B/2, 2B/3)
# cairn::geometry is all three.
cairn_module(cairn_geometry_core
  SOURCES src/polygon.cc src/detail/cgal_ops.cc
  PUBLIC Eigen3::Eigen cairn_common
  PRIVATE CGAL::CGAL)
cairn_module(cairn_geometry_stewart
  SOURCES src/stewart.cc src/stewart_constraints.cc src/stewart_fk.cc src/stewart_calibration.cc
          src/stewart_workspace.cc
  PUBLIC cairn_geometry_core
  PRIVATE fcl)
cairn_module(cairn_geometry_arms
  SOURCES src/serial_chain.cc src/arm_presets.cc src/inverse_kinematics.cc src/generalized_inverse.cc
          src/state_transfer.cc src/singularity.cc src/detail/symbolic_singularity.cc src/manipulability_map.cc
  PUBLIC cairn_geometry_core
  PRIVATE PkgConfig::GINAC)

add_library(cairn_geometry INTERFACE)
add_library(cairn::geometry ALIAS cairn_geometry)
target_link_libraries(cairn_geometry INTERFACE cairn_geometry_core cairn_geometry_stewart cairn_geometry_arms)
# CGAL 5 is header-only; its exact kernel needs GMP/MPFR, pulled in by CGAL::CGAL.

# CGAL's templates dominate compile time; sanitizing them buys nothing for our thin wrapper and
# costs minutes, so the sanitizer build leaves this one TU uninstrumented and without debug info.
# GCC 12 reports false maybe-uninitialized warnings inside CGAL/Boost templates at -O2.
if(CAIRN_SANITIZE)
  set_source_files_properties(src/detail/cgal_ops.cc PROPERTIES
    COMPILE_OPTIONS "-fno-sanitize=all;-g0;$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>")
else()
  set_source_files_properties(src/detail/cgal_ops.cc PROPERTIES
    COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>")
endif()
