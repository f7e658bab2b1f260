#pragma once
// Shared by the libFuzzer harnesses (scripts/fuzz): an embedded query context that behaves like
// cairnd's (no client-named files, a deadline on every request) and a temporary file per process.
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

#include "cairn/services/arm_messages.h"
#include "cairn/services/query_context.h"
#include "cairn/services/stewart_messages.h"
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

/// Grids and iterations that are inside the work budgets (a few seconds in Release) but take
/// minutes under ASan + UBSan + coverage (about 100x slower): decoded and validated, not run.
/// The budgets themselves are tested in tests/services/work_budget_test.cc.
template <typename Request>
bool TooSlowUnderSanitizers(const Request&) {
  return false;
}
inline bool TooSlowUnderSanitizers(const services::WorkspaceMapRequestMsg& r) {
  return double(r.cells_i) * r.cells_j > 2500;
}
inline bool TooSlowUnderSanitizers(const services::StewartWorkspaceRequestMsg& r) { return !(r.resolution >= 0.1); }
inline bool TooSlowUnderSanitizers(const services::StewartCalibrateRequestMsg& r) {
  return double(r.measurements.size()) * r.max_iterations > 2000;
}

/// Writes `text` to `path` (replacing it).
inline void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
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
