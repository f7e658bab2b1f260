#include "cairn/services/query_context.h"

#include <sys/stat.h>

#include <filesystem>

namespace cairn::services {

Result<std::string> ResolveMapFile(const QueryContext& context, const std::string& name) {
  if (context.open_client_files) return name;
  if (context.maps_dir.empty())
    return Error{"cairnd does not open files named by clients; its operator can offer maps by name with --maps-dir"};
  if (name.empty() || name.find('/') != std::string::npos || name == "." || name == ".." ||
      name.find('\0') != std::string::npos)
    return Error{"map name \"" + name + "\" must be a plain file name inside cairnd's --maps-dir"};
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path dir = fs::canonical(context.maps_dir, ec);
  if (ec)
    return Error{"cairnd's --maps-dir is not readable"};
  const fs::path candidate = fs::canonical(dir / name, ec);  // resolves symlinks
  if (ec || candidate.parent_path() != dir)
    return Error{"no map named \"" + name + "\" in cairnd's --maps-dir"};
  struct stat st {};
  if (::stat(candidate.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
    return Error{"map \"" + name + "\" is not a regular file"};
  return candidate.string();
}

std::chrono::steady_clock::time_point Deadline(const QueryContext& context, int request_deadline_ms) {
  const int ms = request_deadline_ms > 0 ? request_deadline_ms : context.default_deadline_ms;
  if (ms <= 0) return std::chrono::steady_clock::time_point::max();
  return context.received + std::chrono::milliseconds(ms);
}

}  // namespace cairn::services
