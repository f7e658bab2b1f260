add_executable(make_runway make_runway.cc)
target_link_libraries(make_runway PRIVATE cairn::services CLI11::CLI11 cairn_warnings)
