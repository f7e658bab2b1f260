// The translation unit that builds the tests' precompiled header (tests/CMakeLists.txt,
// cairn_test_pch): every test reuses it instead of parsing gtest, Eigen and nlohmann::json again.
