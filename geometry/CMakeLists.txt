add_library(cairn_geometry
  src/polygon.cc
  src/detail/cgal_ops.cc
)
add_library(cairn::geometry ALIAS cairn_geometry)
target_include_directories(cairn_geometry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cairn_geometry PRIVATE CGAL::CGAL cairn_warnings)
# CGAL 5 is header-only; its exact kernel needs GMP/MPFR, pulled in by CGAL::CGAL.
