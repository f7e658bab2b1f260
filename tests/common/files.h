#pragma once
// Test inputs read whole: a file's bytes ("" when it cannot be read: the test's own assertion on
// the content then fails with what it expected), and a documented example's text.
#include <fstream>
#include <sstream>
#include <string>

namespace cairn::testing {

inline std::string ReadFileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// docs/examples/`name` of the source tree.
inline std::string DocsExample(const std::string& name) {
  return ReadFileBytes(std::string(CAIRN_SOURCE_DIR) + "/docs/examples/" + name);
}

}  // namespace cairn::testing
