#include "cairn/services/data_paths.h"

#include <cstdlib>
#include <filesystem>

namespace cairn::services {

std::string DefaultDataDir() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("CAIRN_DATA_DIR"); env && *env) return env;
  // No source-tree path is compiled in: the data is found from where the executable lies, in a
  // build tree (build/bin/cairn -> data/) or an install prefix (bin/cairn -> share/cairn/data/).
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    for (fs::path dir = exe.parent_path(); !dir.empty(); dir = dir.parent_path()) {
      for (const fs::path& candidate : {dir / "data", dir / "share" / "cairn" / "data"})
        if (fs::exists(candidate / "runway" / "craters.json", ec)) return candidate.string();
      if (dir == dir.root_path()) break;
    }
  }
  return "data";  // relative to the working directory, as a last resort
}

std::string DefaultRunwayDir() { return DefaultDataDir() + "/runway"; }

}  // namespace cairn::services
