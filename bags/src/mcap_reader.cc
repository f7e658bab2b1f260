#include "mcap_reader.h"

#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include <cstring>
#include <memory>

namespace cairn::bags::detail {
namespace {

constexpr char kMagic[8] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};
enum Op : uint8_t {
  kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05, kChunk = 0x06,
  kChunkIndex = 0x08, kStatistics = 0x0B, kDataEnd = 0x0F
};

// Little-endian fields off a byte range; every read checked against the range's end.
class Fields {
 public:
  Fields(const uint8_t* p, size_t n) : p_(p), end_(p + n) {}
  template <typename T>
  bool Get(T* v) {
    if (static_cast<size_t>(end_ - p_) < sizeof(T)) return false;
    std::memcpy(v, p_, sizeof(T));  // MCAP is little-endian, as this machine
    p_ += sizeof(T);
    return true;
  }
  bool Bytes(size_t n, const uint8_t** out) {
    if (static_cast<size_t>(end_ - p_) < n) return false;
    *out = p_;
    p_ += n;
    return true;
  }
  bool Str(std::string* s) {
    uint32_t n;
    const uint8_t* b;
    if (!Get(&n) || !Bytes(n, &b)) return false;
    s->assign(reinterpret_cast<const char*>(b), n);
    return true;
  }
  const uint8_t* at() const { return p_; }
  size_t left() const { return static_cast<size_t>(end_ - p_); }

 private:
  const uint8_t* p_;
  const uint8_t* end_;
};

struct State {
  std::string path;
  std::map<uint16_t, McapSchema> schemas;
  std::map<uint16_t, McapChannel> channels;
  const McapVisitor* visit;
};

Error Bad(const State& s, uint64_t offset, const std::string& what) {
  return Error{s.path + ": MCAP record at offset " + std::to_string(offset) + ": " + what};
}

Status Decompress(const State& s, uint64_t offset, const std::string& compression, const uint8_t* in, size_t n,
                  uint64_t size, std::vector<uint8_t>* out) {
  out->resize(size);
  if (compression.empty()) {
    if (n != size) return Bad(s, offset, "an uncompressed chunk of " + std::to_string(n) + " bytes declares " +
                                             std::to_string(size));
    if (n > 0) std::memcpy(out->data(), in, n);  // an empty chunk: no pointer to copy from
    return Status();
  }
  if (compression == "zstd") {
    const size_t got = ZSTD_decompress(out->data(), size, in, n);
    if (ZSTD_isError(got) || got != size)
      return Bad(s, offset, std::string("zstd chunk does not decompress to its declared ") + std::to_string(size) +
                                " bytes" + (ZSTD_isError(got) ? std::string(": ") + ZSTD_getErrorName(got) : ""));
    return Status();
  }
  if (compression == "lz4") {
    LZ4F_dctx* ctx = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) return Bad(s, offset, "lz4 context");
    std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> owned(ctx, LZ4F_freeDecompressionContext);
    size_t produced = 0, consumed = 0;
    while (consumed < n) {
      size_t dst = size - produced, src = n - consumed;
      const size_t r = LZ4F_decompress(ctx, out->data() + produced, &dst, in + consumed, &src, nullptr);
      if (LZ4F_isError(r)) return Bad(s, offset, std::string("lz4 chunk: ") + LZ4F_getErrorName(r));
      produced += dst, consumed += src;
      if (r == 0) break;
      if (dst == 0 && src == 0) break;
    }
    if (produced != size) return Bad(s, offset, "lz4 chunk does not decompress to its declared " + std::to_string(size) + " bytes");
    return Status();
  }
  return Bad(s, offset, "chunk compression '" + compression + "' is not supported (none, lz4, zstd are)");
}

Status Record(State& s, uint64_t offset, uint8_t op, const uint8_t* body, size_t n);

// The records of a chunk, in order.
Status Records(State& s, uint64_t chunk_offset, const uint8_t* p, size_t n) {
  Fields f(p, n);
  while (f.left() > 0) {
    const uint64_t at = chunk_offset;  // offsets inside a chunk are reported as the chunk's
    uint8_t op;
    uint64_t len;
    const uint8_t* body;
    if (!f.Get(&op) || !f.Get(&len) || len > f.left() || !f.Bytes(static_cast<size_t>(len), &body))
      return Bad(s, at, "a record inside the chunk runs past the chunk's end");
    CAIRN_RETURN_IF_ERROR(Record(s, at, op, body, static_cast<size_t>(len)));
  }
  return Status();
}

Status Record(State& s, uint64_t offset, uint8_t op, const uint8_t* body, size_t n) {
  Fields f(body, n);
  switch (op) {
    case kSchema: {
      McapSchema schema;
      uint32_t len;
      const uint8_t* data;
      if (!f.Get(&schema.id) || !f.Str(&schema.name) || !f.Str(&schema.encoding) || !f.Get(&len) ||
          !f.Bytes(len, &data))
        return Bad(s, offset, "a Schema record shorter than its fields");
      schema.data.assign(reinterpret_cast<const char*>(data), len);
      s.schemas[schema.id] = std::move(schema);
      return Status();
    }
    case kChannel: {
      McapChannel c;
      if (!f.Get(&c.id) || !f.Get(&c.schema_id) || !f.Str(&c.topic) || !f.Str(&c.message_encoding))
        return Bad(s, offset, "a Channel record shorter than its fields");
      s.channels[c.id] = std::move(c);
      return Status();
    }
    case kMessage: {
      McapMessage m;
      uint32_t sequence;
      if (!f.Get(&m.channel_id) || !f.Get(&sequence) || !f.Get(&m.log_time) || !f.Get(&m.publish_time))
        return Bad(s, offset, "a Message record shorter than its fields");
      m.data = f.at(), m.size = f.left();
      auto c = s.channels.find(m.channel_id);
      if (c == s.channels.end())
        return Bad(s, offset, "a message on channel " + std::to_string(m.channel_id) + ", which no Channel record declared");
      const McapSchema* schema = nullptr;
      if (c->second.schema_id != 0) {
        auto it = s.schemas.find(c->second.schema_id);
        if (it == s.schemas.end())
          return Bad(s, offset, "channel " + c->second.topic + " names schema " + std::to_string(c->second.schema_id) +
                                    ", which no Schema record declared");
        schema = &it->second;
      }
      return (*s.visit)(c->second, schema, m);
    }
    case kChunk: {
      uint64_t start, end, size, records;
      uint32_t crc;
      std::string compression;
      const uint8_t* data;
      if (!f.Get(&start) || !f.Get(&end) || !f.Get(&size) || !f.Get(&crc) || !f.Str(&compression) ||
          !f.Get(&records) || records > f.left() || !f.Bytes(static_cast<size_t>(records), &data))
        return Bad(s, offset, "a Chunk record shorter than its fields");
      if (size > kMaxChunkBytes)
        return Bad(s, offset, "a chunk declares " + std::to_string(size) + " uncompressed bytes, more than " +
                                  std::to_string(kMaxChunkBytes));
      std::vector<uint8_t> plain;
      CAIRN_RETURN_IF_ERROR(Decompress(s, offset, compression, data, static_cast<size_t>(records), size, &plain));
      if (crc != 0 && crc32(0, plain.data(), static_cast<uInt>(plain.size())) != crc)
        return Bad(s, offset, "the chunk's CRC does not match its contents (a damaged file)");
      return Records(s, offset, plain.data(), plain.size());
    }
    default:
      return Status();  // headers, indexes, attachments, metadata, statistics: not needed here
  }
}

// A map<uint16, uint64> of the summary records: a byte length, then (key, value) pairs.
bool ReadU16U64Map(Fields& f, std::map<uint16_t, uint64_t>* out) {
  uint32_t bytes;
  const uint8_t* p;
  if (!f.Get(&bytes) || !f.Bytes(bytes, &p) || bytes % 10 != 0) return false;
  Fields m(p, bytes);
  while (m.left() > 0) {
    uint16_t k;
    uint64_t v;
    if (!m.Get(&k) || !m.Get(&v)) return false;
    (*out)[k] = v;
  }
  return true;
}

// The summary section's records into `out`; false on anything malformed.
bool SummaryRecords(const std::string& path, const uint8_t* p, size_t n, McapSummary* out) {
  McapVisitor none = [](const McapChannel&, const McapSchema*, const McapMessage&) { return Status(); };
  State s{path, {}, {}, &none};
  Fields f(p, n);
  while (f.left() > 0) {
    uint8_t op;
    uint64_t len;
    const uint8_t* body;
    if (!f.Get(&op) || !f.Get(&len) || len > f.left() || !f.Bytes(static_cast<size_t>(len), &body)) return false;
    Fields r(body, static_cast<size_t>(len));
    if (op == kSchema || op == kChannel) {
      if (!Record(s, 0, op, body, static_cast<size_t>(len)).ok()) return false;
    } else if (op == kStatistics) {
      uint16_t schemas;
      uint32_t channels, attachments, metadata, chunks;
      if (!r.Get(&out->message_count) || !r.Get(&schemas) || !r.Get(&channels) || !r.Get(&attachments) ||
          !r.Get(&metadata) || !r.Get(&chunks) || !r.Get(&out->message_start_time) || !r.Get(&out->message_end_time) ||
          !ReadU16U64Map(r, &out->channel_message_counts))
        return false;
      out->has_statistics = true;
    } else if (op == kChunkIndex) {
      McapSummary::Chunk c;
      uint64_t start_time, end_time;
      std::map<uint16_t, uint64_t> index_offsets;
      if (!r.Get(&start_time) || !r.Get(&end_time) || !r.Get(&c.start_offset) || !r.Get(&c.length) ||
          !ReadU16U64Map(r, &index_offsets))
        return false;
      for (const auto& [channel, offset] : index_offsets) c.channels.push_back(channel);
      out->chunks.push_back(std::move(c));
    }
  }
  out->schemas = std::move(s.schemas);
  out->channels = std::move(s.channels);
  return true;
}

}  // namespace

std::optional<McapSummary> ReadMcapSummary(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  in.seekg(0, std::ios::end);
  const uint64_t file_size = static_cast<uint64_t>(in.tellg());
  // The footer record (opcode, length 20, summary_start, summary_offset_start, summary_crc) and
  // the closing magic: the file's last 37 bytes.
  constexpr uint64_t kFooterBytes = 1 + 8 + 20, kTail = kFooterBytes + 8;
  if (file_size < 8 + kTail) return std::nullopt;
  std::vector<uint8_t> tail(kTail);
  in.seekg(static_cast<std::streamoff>(file_size - kTail));
  if (!in.read(reinterpret_cast<char*>(tail.data()), kTail) || std::memcmp(tail.data() + kFooterBytes, kMagic, 8) != 0)
    return std::nullopt;
  Fields f(tail.data(), kFooterBytes);
  uint8_t op;
  uint64_t len, summary_start, summary_offset_start;
  uint32_t crc;
  if (!f.Get(&op) || !f.Get(&len) || op != kFooter || len != 20 || !f.Get(&summary_start) ||
      !f.Get(&summary_offset_start) || !f.Get(&crc))
    return std::nullopt;
  const uint64_t footer_at = file_size - kTail;
  if (summary_start == 0 || summary_start < 8 || summary_start >= footer_at || footer_at - summary_start > kMaxChunkBytes)
    return std::nullopt;
  const uint64_t summary_end = summary_offset_start != 0 && summary_offset_start > summary_start &&
                                       summary_offset_start <= footer_at
                                   ? summary_offset_start
                                   : footer_at;
  std::vector<uint8_t> section(static_cast<size_t>(footer_at - summary_start));
  in.seekg(static_cast<std::streamoff>(summary_start));
  if (!in.read(reinterpret_cast<char*>(section.data()), static_cast<std::streamsize>(section.size())))
    return std::nullopt;
  if (crc != 0) {  // CRC of the summary section and the footer up to summary_offset_start
    uLong c = crc32(0, section.data(), static_cast<uInt>(section.size()));
    c = crc32(c, tail.data(), static_cast<uInt>(1 + 8 + 8 + 8));
    if (c != crc) return std::nullopt;
  }
  McapSummary summary;
  if (!SummaryRecords(path, section.data(), static_cast<size_t>(summary_end - summary_start), &summary))
    return std::nullopt;
  return summary;
}

Status ReadMcapChunk(const std::string& path, const McapSummary& summary, uint64_t offset, uint64_t length,
                     const McapVisitor& visit) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open"};
  State s{path, summary.schemas, summary.channels, &visit};
  in.seekg(0, std::ios::end);
  const uint64_t file_size = static_cast<uint64_t>(in.tellg());
  if (length < 9 || length > kMaxChunkBytes + 4096 || offset > file_size || length > file_size - offset)
    return Bad(s, offset, "a chunk index names " + std::to_string(length) + " bytes, not a chunk inside the " +
                              std::to_string(file_size) + "-byte file");
  std::vector<uint8_t> record(static_cast<size_t>(length));
  in.seekg(static_cast<std::streamoff>(offset));
  if (!in.read(reinterpret_cast<char*>(record.data()), static_cast<std::streamsize>(length)))
    return Bad(s, offset, "a chunk index names bytes past the file's end");
  Fields f(record.data(), record.size());
  uint8_t op;
  uint64_t len;
  const uint8_t* body;
  if (!f.Get(&op) || !f.Get(&len) || op != kChunk || len != length - 9 || !f.Bytes(static_cast<size_t>(len), &body))
    return Bad(s, offset, "a chunk index points at no Chunk record");
  return Record(s, offset, op, body, static_cast<size_t>(len));
}

bool LooksLikeMcap(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  return in.read(magic, 8) && std::memcmp(magic, kMagic, 8) == 0;
}

Status ScanMcap(const std::string& path, const McapVisitor& visit) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open"};
  in.seekg(0, std::ios::end);
  const uint64_t file_size = static_cast<uint64_t>(in.tellg());
  in.seekg(0);
  char magic[8];
  if (!in.read(magic, 8) || std::memcmp(magic, kMagic, 8) != 0) return Error{path + ": not an MCAP file (no magic)"};
  State s{path, {}, {}, &visit};
  uint64_t offset = 8;
  std::vector<uint8_t> body;
  bool data_end = false;
  while (offset < file_size) {
    uint8_t op;
    uint64_t len;
    if (file_size - offset == 8) break;  // the trailing magic
    if (file_size - offset < 9) return Bad(s, offset, "the file ends inside a record's opcode and length (truncated)");
    in.read(reinterpret_cast<char*>(&op), 1);
    in.read(reinterpret_cast<char*>(&len), 8);
    if (len > file_size - offset - 9)
      return Bad(s, offset, "declares " + std::to_string(len) + " bytes, past the end of the " +
                                std::to_string(file_size) + "-byte file (truncated or damaged)");
    if (op == kDataEnd || op == kFooter) {  // the summary section is not needed to read messages
      data_end = true;
      break;
    }
    if (len > kMaxChunkBytes + 4096) return Bad(s, offset, "a record of " + std::to_string(len) + " bytes");
    body.resize(static_cast<size_t>(len));
    if (!in.read(reinterpret_cast<char*>(body.data()), static_cast<std::streamsize>(len)))
      return Bad(s, offset, "cannot be read");
    CAIRN_RETURN_IF_ERROR(Record(s, offset, op, body.data(), body.size()));
    offset += 9 + len;
  }
  if (!data_end)
    return Error{path + ": the file ends at byte " + std::to_string(file_size) +
                 " before its DataEnd record (truncated: a recording that was not closed?)"};
  return Status();
}

}  // namespace cairn::bags::detail
