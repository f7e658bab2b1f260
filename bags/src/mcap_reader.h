#pragma once
// Internal to bags/: MCAP files read to the published specification (mcap.dev/spec; no C++ MCAP
// library is packaged for Debian 12). Records are scanned in file order through the data section:
// chunks (compression none, lz4 or zstd) are decompressed and their CRC checked; every length is
// checked against what holds it before anything is read or allocated.
#include <cstdint>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "cairn/common/result.h"

namespace cairn::bags::detail {

struct McapSchema {
  uint16_t id = 0;
  std::string name, encoding, data;
};
struct McapChannel {
  uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding;
};
struct McapMessage {
  uint16_t channel_id = 0;
  uint64_t log_time = 0, publish_time = 0;
  const uint8_t* data = nullptr;
  size_t size = 0;
};

/// Largest chunk (uncompressed) and schema read; a bigger declared size is refused, not allocated.
constexpr uint64_t kMaxChunkBytes = uint64_t{1} << 30;

/// Called for each message in file order with its channel and schema (null for schema id 0).
using McapVisitor = std::function<Status(const McapChannel&, const McapSchema*, const McapMessage&)>;

/// Reads `path` from its leading magic to the data section's end (or the file's end), visiting
/// every message. Errors name the file, the record's offset and what is wrong.
Status ScanMcap(const std::string& path, const McapVisitor& visit);

/// True if `path` starts with MCAP's magic.
bool LooksLikeMcap(const std::string& path);

}  // namespace cairn::bags::detail
