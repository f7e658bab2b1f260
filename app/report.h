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
#include <sys/resource.h>
#include <unistd.h>
#include <cstdlib>
#include <new>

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

/// A command's memory ceiling (issue "Hostile input, second round": small files that asked for
/// gigabytes): the address space is limited to CAIRN_MEMORY_LIMIT_MB, by default three quarters of
/// the machine's memory, so an over-budget job ends in std::bad_alloc — reported by
/// OutOfMemoryMessage — instead of the kernel's OOM killer or swapping. Not under the sanitizers,
/// which reserve terabytes of address space for their shadow memory.
inline size_t& MemoryCeilingMb() {
  static size_t mb = 0;
  return mb;
}
inline void ApplyMemoryCeiling() {
#if defined(__SANITIZE_ADDRESS__)
  return;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  return;
#endif
#endif
  size_t mb = static_cast<size_t>(sysconf(_SC_PHYS_PAGES)) / 1024 * static_cast<size_t>(sysconf(_SC_PAGESIZE)) / 1024 * 3 / 4;
  if (const char* env = std::getenv("CAIRN_MEMORY_LIMIT_MB"); env && *env) {
    char* end = nullptr;
    const unsigned long long v = std::strtoull(env, &end, 10);
    if (*end == '\0' && v >= 64) mb = static_cast<size_t>(v);
  }
  // Shared libraries, thread stacks and DDS's pools take address space the job does not use:
  // 1 GiB of it is not counted against the ceiling.
  rlimit limit{};
  limit.rlim_cur = limit.rlim_max = static_cast<rlim_t>(mb + 1024) << 20;
  rlimit now{};
  if (getrlimit(RLIMIT_AS, &now) == 0 && now.rlim_cur != RLIM_INFINITY && now.rlim_cur < limit.rlim_cur) return;
  if (setrlimit(RLIMIT_AS, &limit) == 0) MemoryCeilingMb() = mb;
}
inline std::string OutOfMemoryMessage() {
  return "out of memory: the job needs more than its ceiling of " + std::to_string(MemoryCeilingMb()) +
         " MiB (CAIRN_MEMORY_LIMIT_MB; default three quarters of this machine's memory); give it smaller inputs, a "
         "coarser resolution, or a higher ceiling";
}

}  // namespace cairn::app
