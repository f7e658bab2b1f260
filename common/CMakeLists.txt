# Vocabulary every module shares (Status, Result<T>, Error); header-only.
add_library(cairn_common INTERFACE)
add_library(cairn::common ALIAS cairn_common)
target_include_directories(cairn_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
