#pragma once
// Where Cairn's bundled data (the runway, the drive log) is found. Nothing of the build machine
// is compiled in.
#include <string>

namespace cairn::services {

/// $CAIRN_DATA_DIR, else the nearest `data/` (build tree) or `share/cairn/data/` (install prefix)
/// above the running executable that holds a runway, else "data" (relative to the working
/// directory).
std::string DefaultDataDir();
/// DefaultDataDir() + "/runway" (default for `cairn demo`, cairnd's crater set and friends).
std::string DefaultRunwayDir();

}  // namespace cairn::services
