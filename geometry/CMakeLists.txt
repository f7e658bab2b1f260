add_library(cairn_geometry
  src/polygon.cc
  src/detail/cgal_ops.cc
  src/stewart.cc
  src/stewart_constraints.cc
  src/stewart_fk.cc
  src/stewart_calibration.cc
  src/stewart_workspace.cc
  src/generalized_inverse.cc
  src/serial_chain.cc
  src/arm_presets.cc
  src/inverse_kinematics.cc
  src/manipulability_map.cc
  src/state_transfer.cc
  src/singularity.cc
  src/detail/symbolic_singularity.cc
)
add_library(cairn::geometry ALIAS cairn_geometry)
target_include_directories(cairn_geometry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cairn_geometry PUBLIC Eigen3::Eigen PRIVATE CGAL::CGAL fcl PkgConfig::GINAC cairn_warnings)
# CGAL 5 is header-only; its exact kernel needs GMP/MPFR, pulled in by CGAL::CGAL.

# CGAL's templates dominate compile time; sanitizing them buys nothing for our thin wrapper and
# costs minutes, so the sanitizer build leaves this one TU uninstrumented and without debug info.
# GCC 12 reports false maybe-uninitialized warnings inside CGAL/Boost templates at -O2.
if(CAIRN_SANITIZE)
  set_source_files_properties(src/detail/cgal_ops.cc PROPERTIES
    COMPILE_OPTIONS "-fno-sanitize=all;-g0;-Wno-maybe-uninitialized")
else()
  set_source_files_properties(src/detail/cgal_ops.cc PROPERTIES
    COMPILE_OPTIONS "-Wno-maybe-uninitialized")
endif()
