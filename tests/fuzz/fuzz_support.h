#pragma once
// Shared by the libFuzzer harnesses (scripts/fuzz): an embedded query context that behaves like
// cairnd's (no client-named files, a deadline on every request) and a temporary file per process.
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

#include "cairn/services/query_context.h"
#include "cairn/services/world.h"

namespace cairn::fuzz {

inline services::QueryContext ServedContext() {
  static const services::World world;  // no crater set: requests carry their own
  services::QueryContext context;
  context.world = &world;
  context.open_client_files = false;  // as in cairnd: a request never opens a path it names
  context.default_deadline_ms = 2000;
  context.received = std::chrono::steady_clock::now();
  return context;
}

/// Writes `size` bytes to this process's scratch file with the given suffix and returns its path.
inline std::string ScratchFile(const uint8_t* data, size_t size, const std::string& suffix) {
  const char* dir = std::getenv("TMPDIR");
  const std::string path = std::string(dir && *dir ? dir : "/tmp") + "/cairn_fuzz_" + std::to_string(::getpid()) + suffix;
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), size);
  return path;
}

/// A finding: libFuzzer reports the input that got here.
[[noreturn]] inline void Fail() { std::abort(); }

}  // namespace cairn::fuzz
