#pragma once
// What a command tells its user: lines of text, or with --json (every command has the flag) one
// JSON object on stdout with the same facts as fields plus "exit_code", so scripts never parse
// prose. Commands whose output is already JSON (query, build-map, stereo, record, play, world
// publish, workspace) print it either way.
#include <cstdarg>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

namespace cairn::app {

/// Set once by main from the command's --json flag.
inline bool& JsonOutput() {
  static bool json = false;
  return json;
}

class Report {
 public:
  /// A line for people (printf format); dropped under --json.
  void Say(const char* format, ...) __attribute__((format(printf, 2, 3))) {
    if (JsonOutput()) return;
    va_list args;
    va_start(args, format);
    std::vprintf(format, args);
    va_end(args);
    std::fflush(stdout);
  }
  nlohmann::json& operator[](const char* key) { return fields_[key]; }
  /// Under --json prints the object (with "exit_code"); returns `exit_code`.
  int Done(int exit_code) {
    if (JsonOutput()) {
      fields_["exit_code"] = exit_code;
      std::cout << fields_.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << std::endl;
    }
    return exit_code;
  }

 private:
  nlohmann::json fields_ = nlohmann::json::object();
};

/// A failure: the message on stderr, and under --json also {"error": ..., "exit_code": ...} on
/// stdout. Returns `exit_code`.
inline int ReportFailure(const std::string& message, int exit_code) {
  std::cerr << "cairn: " << message << "\n";
  if (JsonOutput())
    std::cout << nlohmann::json{{"error", message}, {"exit_code", exit_code}}.dump(
                     2, ' ', false, nlohmann::json::error_handler_t::replace)
              << std::endl;
  return exit_code;
}

}  // namespace cairn::app
