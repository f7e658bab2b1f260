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
  kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05, kChunk = 0x06, kDataEnd = 0x0F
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

}  // namespace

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
