#pragma once
// Reading files a user or a request names without trusting them: only regular files (a FIFO
// would block the reader forever, /dev/zero would fill memory), at most a stated size, and
// OctoMap formats checked against their own headers before OctoMap allocates from them.
#include <cstddef>
#include <optional>
#include <string>

#include "cairn/common/result.h"

namespace cairn::perception {

/// Largest map, cloud or log file Cairn reads (4 GiB).
inline constexpr size_t kMaxInputFileBytes = size_t{4} << 30;

/// The whole content of a regular file of at most `max_bytes`; the reason for anything else
/// (missing, a FIFO, a device, a directory, too large, a read error).
Result<std::string> ReadRegularFile(const std::string& path, size_t max_bytes);

/// Whether `path` is a regular file of at most `max_bytes`; the reason otherwise.
Status CheckRegularFile(const std::string& path, size_t max_bytes);

/// Walks an OctoMap binary ScanGraph (.graph) without allocating from its counts: every count
/// must fit in the bytes that follow, every vector field must say 3 (quaternions 4), and the file
/// must end exactly after its last edge. OctoMap's own reader asserts on a truncated file
/// (`pc_size == this->size()`) and reserves whatever a count says; this check runs first.
Status CheckScanGraphFile(const std::string& path);

/// Checks the text header of an OctoMap tree stream (`.bt` "# Octomap OcTree binary file" or
/// `.ot` "# Octomap OcTree file"): known keys, a finite resolution in [1e-4, 1e4] m and a node
/// count that the data after the header can hold.
Status CheckOctreeHeader(const std::string& bytes);

}  // namespace cairn::perception
