#pragma once
// Internal to bags/: a rosbag2 bag directory — `metadata.yaml` and the storage files it names, in
// its order (a split bag) — as the list of files to read.
#include <string>
#include <vector>

#include "cairn/common/result.h"

namespace cairn::bags::detail {

/// True for a directory holding a metadata.yaml.
bool IsBagDirectory(const std::string& path);

/// The storage files of bag directory `dir`, in metadata.yaml's order; an error names a missing
/// file, a storage other than sqlite3 or mcap, or file-level compression.
Result<std::vector<std::string>> BagDirectoryFiles(const std::string& dir);

}  // namespace cairn::bags::detail
