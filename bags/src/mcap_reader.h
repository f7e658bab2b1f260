#pragma once
// Internal to bags/: MCAP files read to the published specification (mcap.dev/spec; no C++ MCAP
// library is packaged for Debian 12). Records are scanned in file order through the data section:
// chunks (compression none, lz4 or zstd) are decompressed and their CRC checked; every length is
// checked against what holds it before anything is read or allocated.
#include <cstdint>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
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

/// What an MCAP file's summary section says (mcap.dev/spec: Schema, Channel, Statistics and
/// ChunkIndex records), when the footer points at one and its CRC matches.
struct McapSummary {
  std::map<uint16_t, McapSchema> schemas;
  std::map<uint16_t, McapChannel> channels;
  bool has_statistics = false;
  uint64_t message_count = 0, message_start_time = 0, message_end_time = 0;
  std::map<uint16_t, uint64_t> channel_message_counts;
  struct Chunk {
    uint64_t start_offset = 0, length = 0;
    std::vector<uint16_t> channels;  // the channels the chunk holds messages of
  };
  std::vector<Chunk> chunks;
};

/// The summary of `path`; nullopt when it has none, or it is damaged (a CRC or a length that does
/// not match, a record cut short): the caller then scans the data section.
std::optional<McapSummary> ReadMcapSummary(const std::string& path);

/// The messages of the chunk at `offset` (a ChunkIndex's chunk_start_offset), with the summary's
/// schemas and channels; an error if no Chunk record whole lies there.
Status ReadMcapChunk(const std::string& path, const McapSummary& summary, uint64_t offset, uint64_t length,
                     const McapVisitor& visit);

}  // namespace cairn::bags::detail
