#include "cairn/services/sensor_log.h"
#include "cairn/geometry/polygon.h"
#include "cairn/perception/bounded_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace cairn::services {
namespace {

constexpr char kHeader[] = "CAIRNLOG1\n";  // 10 bytes
constexpr size_t kHeaderSize = 10;
constexpr uint32_t kMagic = 0x4c4e5243;  // "CRNL"
constexpr uint32_t kMaxRecord = 512u << 20;

uint32_t Crc32(const char* data, size_t n) {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = c & 1 ? 0xedb88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  uint32_t c = 0xffffffffu;
  for (size_t i = 0; i < n; ++i) c = table[(c ^ static_cast<uint8_t>(data[i])) & 0xff] ^ (c >> 8);
  return c ^ 0xffffffffu;
}

// Little-endian binary helpers.
struct Out {
  std::string b;
  template <typename T>
  void Put(T v) {
    b.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void Vec(const Eigen::Vector3d& v) { Put(v.x()), Put(v.y()), Put(v.z()); }
};
struct In {
  const char* p;
  const char* end;
  bool ok = true;
  template <typename T>
  T Get() {
    T v{};
    if (end - p < static_cast<std::ptrdiff_t>(sizeof v)) {
      ok = false;
      return v;
    }
    std::memcpy(&v, p, sizeof v);
    p += sizeof v;
    return v;
  }
  Eigen::Vector3d Vec() {
    const double x = Get<double>(), y = Get<double>(), z = Get<double>();
    return {x, y, z};
  }
};

// A cloud record's optional trailer: its ground count and sensor model (hit, miss, min, max).
constexpr size_t kCloudTrailer = sizeof(uint32_t) + 4 * sizeof(double);

std::string Payload(const SensorSample& s) {
  Out o;
  o.Put(static_cast<uint8_t>(s.kind));
  o.Put(s.seq);
  o.Put(s.t);
  switch (s.kind) {
    case SampleKind::kCloud:
      o.Vec(s.cloud.origin);
      o.Put(s.cloud.max_range);
      o.Put(static_cast<uint32_t>(s.cloud.points.size()));
      for (const auto& p : s.cloud.points) o.Put(p.x()), o.Put(p.y()), o.Put(p.z());
      // The ground and model trailer, only when either is set: a plain cloud's record is as it
      // was before they existed, so older logs and newer ones read alike.
      if (s.cloud.ground > 0 || s.cloud.model) {
        const perception::SensorModel m = s.cloud.model.value_or(perception::SensorModel{});
        o.Put(s.cloud.ground);
        o.Put(m.prob_hit), o.Put(m.prob_miss), o.Put(m.clamp_min), o.Put(m.clamp_max);
      }
      break;
    case SampleKind::kSonar:
      o.Vec(s.sonar.reading.origin_W);
      o.Vec(s.sonar.reading.axis_W);
      o.Put(s.sonar.reading.range);
      o.Put(s.sonar.model.max_range);
      o.Put(s.sonar.model.half_angle);
      o.Put(s.sonar.model.range_resolution);
      break;
    case SampleKind::kSkin:
      o.Put(static_cast<uint32_t>(s.skin.hits.size()));
      for (const auto& h : s.skin.hits) {
        o.Put(static_cast<int32_t>(h.address)), o.Put(static_cast<int32_t>(h.element)), o.Put(static_cast<int32_t>(h.link));
        o.Vec(h.p_W);
        o.Vec(h.n_W);
        o.Put(h.range);
        o.Put(static_cast<uint8_t>(h.seen));
      }
      break;
    case SampleKind::kCraters:
      o.Put(s.craters.depth);
      o.Put(static_cast<uint32_t>(s.craters.craters.size()));
      for (const auto& ring : s.craters.craters) {
        o.Put(static_cast<uint32_t>(ring.size()));
        for (const auto& v : ring) o.Put(v.x), o.Put(v.y);
      }
      o.Put(s.craters.version);
      break;
  }
  return o.b;
}

std::optional<SensorSample> Decode(const char* p, size_t n) {
  In in{p, p + n};
  SensorSample s;
  s.kind = static_cast<SampleKind>(in.Get<uint8_t>());
  s.seq = in.Get<uint64_t>();
  s.t = in.Get<double>();
  switch (s.kind) {
    case SampleKind::kCloud: {
      s.cloud.origin = in.Vec();
      s.cloud.max_range = in.Get<double>();
      const uint32_t count = in.Get<uint32_t>();
      if (!in.ok || count > n / 12) return std::nullopt;
      s.cloud.points.resize(count);
      for (auto& q : s.cloud.points) {
        const float x = in.Get<float>(), y = in.Get<float>(), z = in.Get<float>();
        q = Eigen::Vector3f(x, y, z);
      }
      if (in.ok && in.end - in.p == static_cast<std::ptrdiff_t>(kCloudTrailer)) {
        s.cloud.ground = in.Get<uint32_t>();
        perception::SensorModel m;
        m.prob_hit = in.Get<double>(), m.prob_miss = in.Get<double>();
        m.clamp_min = in.Get<double>(), m.clamp_max = in.Get<double>();
        s.cloud.model = m;
      }
      break;
    }
    case SampleKind::kSonar:
      s.sonar.reading.origin_W = in.Vec();
      s.sonar.reading.axis_W = in.Vec();
      s.sonar.reading.range = in.Get<double>();
      s.sonar.model.max_range = in.Get<double>();
      s.sonar.model.half_angle = in.Get<double>();
      s.sonar.model.range_resolution = in.Get<double>();
      break;
    case SampleKind::kSkin: {
      const uint32_t count = in.Get<uint32_t>();
      if (!in.ok || count > n / 40) return std::nullopt;
      for (uint32_t i = 0; i < count; ++i) {
        perception::SensorSkin::Hit h{};
        h.address = in.Get<int32_t>(), h.element = in.Get<int32_t>(), h.link = in.Get<int32_t>();
        h.p_W = in.Vec();
        h.n_W = in.Vec();
        h.range = in.Get<double>();
        h.seen = in.Get<uint8_t>() != 0;
        s.skin.hits.push_back(h);
      }
      break;
    }
    case SampleKind::kCraters: {
      s.craters.depth = in.Get<double>();
      const uint32_t count = in.Get<uint32_t>();
      if (!in.ok || count > n / 4) return std::nullopt;
      for (uint32_t i = 0; i < count && in.ok; ++i) {
        const uint32_t m = in.Get<uint32_t>();
        if (!in.ok || m > n / 16) return std::nullopt;
        geometry::Ring ring;
        for (uint32_t k = 0; k < m; ++k) {
          const double x = in.Get<double>(), y = in.Get<double>();
          ring.push_back({x, y});
        }
        s.craters.craters.push_back(ring);
      }
      // The version trailer; records written before it existed end with the rings.
      if (in.ok && in.end - in.p == static_cast<std::ptrdiff_t>(sizeof(uint64_t))) s.craters.version = in.Get<uint64_t>();
      break;
    }
    default:
      return std::nullopt;
  }
  if (!in.ok || in.p != in.end) return std::nullopt;
  return s;
}

// A failure marker: the sample with this sequence number was logged but could not be applied
// live, so replay skips it instead of trying again (docs/world_model.md, "The log").
constexpr uint8_t kFailureMarkerKind = 0x7f;
constexpr uint32_t kMaxMarkerReason = 4096;

std::string MarkerPayload(uint64_t seq, const std::string& reason) {
  Out o;
  o.Put(kFailureMarkerKind);
  o.Put(seq);
  const std::string r = reason.substr(0, kMaxMarkerReason);
  o.Put(static_cast<uint32_t>(r.size()));
  o.b += r;
  return o.b;
}

std::optional<std::pair<uint64_t, std::string>> DecodeMarker(const char* p, size_t n) {
  In in{p, p + n};
  if (in.Get<uint8_t>() != kFailureMarkerKind) return std::nullopt;
  const uint64_t seq = in.Get<uint64_t>();
  const uint32_t len = in.Get<uint32_t>();
  if (!in.ok || len > kMaxMarkerReason || static_cast<size_t>(in.end - in.p) != len) return std::nullopt;
  return std::make_pair(seq, std::string(in.p, len));
}

std::string Frame(const std::string& payload) {
  Out o;
  o.Put(kMagic);
  o.Put(static_cast<uint32_t>(payload.size()));
  o.Put(Crc32(payload.data(), payload.size()));
  return o.b + payload;
}

}  // namespace

std::optional<perception::VoxelUpdate> SampleUpdate(const SensorSample& s, const perception::WorldModel& map) {
  std::vector<Eigen::Vector3d> f, o;
  switch (s.kind) {
    case SampleKind::kCloud: {
      std::vector<Eigen::Vector3d> pts;
      pts.reserve(s.cloud.points.size());
      for (const auto& p : s.cloud.points) pts.push_back(p.cast<double>());
      perception::VoxelUpdate u;
      // A cloud without a model of its own was applied with OctoMap's, whatever the map's.
      const perception::SensorModel model = s.cloud.model.value_or(perception::SensorModel{});
      if (!map.ComputePointCloudUpdate(pts, s.cloud.origin, s.cloud.max_range, &u, &model, s.cloud.ground).ok())
        return std::nullopt;
      return u;
    }
    case SampleKind::kSonar:
      perception::ConeUpdate(s.sonar.reading, s.sonar.model, map.resolution(), &f, &o);
      // Sonar is a poor sensor: softer hit/miss than the default model (docs/world_model.md).
      return map.ComputeVoxelUpdate(f, o, perception::SensorModel{0.65, 0.45, 0.1192, 0.971});
    case SampleKind::kSkin:
      perception::SkinUpdate(s.skin.hits, map.resolution(), &f, &o);
      return map.ComputeVoxelUpdate(f, o, perception::SensorModel{0.8, 0.35, 0.1192, 0.971});
    case SampleKind::kCraters:
      break;
  }
  return std::nullopt;
}

void ApplySample(const SensorSample& s, perception::WorldModel* map, const RegionTable* regions, int shard) {
  if (s.kind == SampleKind::kCraters) {
    // Validated before (ValidateSample checks every polygon), so SetCraters cannot refuse it.
    static_cast<void>(map->SetCraters(s.craters.craters, s.craters.depth));
    return;
  }
  auto u = SampleUpdate(s, *map);
  if (!u) return;
  if (regions) regions->KeepOwned(shard, &*u);
  map->ApplyUpdate(*u);
}

Status TryApplySample(const SensorSample& s, perception::WorldModel* map, const RegionTable* regions, int shard) {
  try {
    ApplySample(s, map, regions, shard);
    return Status();
  } catch (const std::exception& e) {
    return Error{std::string("sample could not be applied: ") + e.what()};
  } catch (...) {
    return Error{"sample could not be applied: unknown exception"};
  }
}

std::string EncodeRecord(const SensorSample& s) { return Frame(Payload(s)); }

std::optional<SensorSample> DecodeRecord(const std::string& rec) {
  if (rec.size() < 12) return std::nullopt;
  uint32_t magic, len, crc;
  std::memcpy(&magic, rec.data(), 4);
  std::memcpy(&len, rec.data() + 4, 4);
  std::memcpy(&crc, rec.data() + 8, 4);
  if (magic != kMagic || rec.size() != 12 + static_cast<size_t>(len) || Crc32(rec.data() + 12, len) != crc)
    return std::nullopt;
  return Decode(rec.data() + 12, len);
}

namespace {

// One good record: a sample, or the failure marker of the sample just before it.
struct Record {
  SensorSample sample;
  bool is_marker = false;
  std::string reason;  // of a marker
};

// Checks the record that would start at `off`: empty when it is whole, carries its marker, its CRC
// matches, it decodes and its sequence number follows `last_seq` (a failure marker repeats the
// sequence number of the unmarked sample it follows); else why not.
std::string CheckRecordAt(const std::string& data, size_t off, uint64_t last_seq, bool can_mark, Record* out,
                          uint32_t* len_out) {
  if (data.size() - off < 12) return "torn record header at byte " + std::to_string(off);
  uint32_t magic, len, crc;
  std::memcpy(&magic, data.data() + off, 4);
  std::memcpy(&len, data.data() + off + 4, 4);
  std::memcpy(&crc, data.data() + off + 8, 4);
  if (magic != kMagic || len > kMaxRecord) return "bad record marker at byte " + std::to_string(off);
  if (data.size() - off - 12 < len)
    return "torn record at byte " + std::to_string(off) + " (" + std::to_string(len) + " bytes announced, " +
           std::to_string(data.size() - off - 12) + " present)";
  const char* payload = data.data() + off + 12;
  if (Crc32(payload, len) != crc) return "CRC mismatch in the record at byte " + std::to_string(off);
  if (len > 0 && static_cast<uint8_t>(payload[0]) == kFailureMarkerKind) {
    auto m = DecodeMarker(payload, len);
    if (!m || !can_mark || m->first != last_seq) return "undecodable failure marker at byte " + std::to_string(off);
    out->is_marker = true;
    out->sample.seq = m->first;
    out->reason = std::move(m->second);
  } else {
    auto s = Decode(payload, len);
    if (!s || s->seq <= last_seq) return "undecodable record at byte " + std::to_string(off);
    out->is_marker = false;
    out->sample = std::move(*s);
  }
  *len_out = len;
  return "";
}

bool WriteAll(int fd, const char* p, size_t n) {
  while (n > 0) {
    const ssize_t k = ::write(fd, p, n);
    if (k <= 0) return false;
    p += k;
    n -= static_cast<size_t>(k);
  }
  return true;
}

}  // namespace

Result<LogReadResult> ReadSensorLog(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    return Error{"cannot open log " + path};
  }
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string data = ss.str();
  LogReadResult r;
  r.file_bytes = data.size();
  if (data.size() < kHeaderSize || data.compare(0, kHeaderSize, kHeader) != 0) {
    return Error{path + " is not a Cairn sensor log (header CAIRNLOG1 missing)"};
  }
  size_t off = kHeaderSize;
  r.good_bytes = off;
  uint64_t last_seq = 0;
  bool can_mark = false;  // the last record read is a sample that no marker follows yet
  const std::string marker(reinterpret_cast<const char*>(&kMagic), 4);
  while (off < data.size()) {
    Record rec;
    uint32_t len = 0;
    const std::string why = CheckRecordAt(data, off, last_seq, can_mark, &rec, &len);
    if (why.empty()) {
      if (rec.is_marker) {
        r.marked_failed.emplace_back(rec.sample.seq, std::move(rec.reason));
        r.samples.pop_back();  // the marked sample is not replayed
        can_mark = false;
      } else {
        last_seq = rec.sample.seq;
        r.samples.push_back(std::move(rec.sample));
        can_mark = true;
      }
      r.record_ranges.emplace_back(off, 12 + len);
      off += 12 + len;
      r.good_bytes = off;
      continue;
    }
    if (r.stop_reason.empty()) r.stop_reason = why;
    // A corrupt record is never a reason to drop the good ones behind it: resynchronise on the
    // next marker that starts a whole, CRC-clean record with a later sequence number.
    size_t next = off + 1;
    bool found = false;
    while ((next = data.find(marker, next)) != std::string::npos) {
      Record probe;
      uint32_t probe_len = 0;
      if (CheckRecordAt(data, next, last_seq, false, &probe, &probe_len).empty()) {
        found = true;
        break;
      }
      ++next;
    }
    can_mark = false;  // a marker never reaches back over an unreadable region
    const size_t end = found ? next : data.size();
    r.bad_ranges.emplace_back(off, end - off);
    if (!found) break;  // the rest is a torn tail (a crash while appending)
    off = next;
  }
  r.last_seq = last_seq;
  return r;
}

namespace {

// Bytes [base, base + buf.size()) of a file, grown on demand with pread.
struct FileWindow {
  int fd = -1;
  size_t size = 0, base = 0, read = 0;
  std::string buf;
  bool Ensure(size_t upto) {
    upto = std::min(upto, size);
    while (base + buf.size() < upto) {
      const size_t have = buf.size();
      buf.resize(upto - base);
      const ssize_t n = ::pread(fd, buf.data() + have, buf.size() - have, static_cast<off_t>(base + have));
      if (n <= 0) {
        buf.resize(have);
        return false;
      }
      buf.resize(have + static_cast<size_t>(n));
      read += static_cast<size_t>(n);
    }
    return true;
  }
  // Makes the whole record announced at `off` (within kMaxRecord) available.
  void EnsureRecord(size_t off) {
    Ensure(off + 12);
    if (base + buf.size() < off + 12) return;
    uint32_t len = 0;
    std::memcpy(&len, buf.data() + (off - base) + 4, 4);
    Ensure(off + 12 + std::min(len, kMaxRecord));
  }
};

}  // namespace

Result<LogPart> ReadSensorLogPart(const std::string& path, int part, int parts) {
  if (parts < 1 || part < 0 || part >= parts) return Error{"log part " + std::to_string(part) + " of " + std::to_string(parts)};
  CAIRN_RETURN_IF_ERROR(perception::CheckRegularFile(path, perception::kMaxInputFileBytes));
  FileWindow w;
  w.fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (w.fd < 0) return Error{"cannot open log " + path};
  struct stat st {};
  ::fstat(w.fd, &st);
  w.size = static_cast<size_t>(st.st_size);
  LogPart out;
  out.file_bytes = w.size;
  std::string header(kHeaderSize, '\0');
  if (w.size < kHeaderSize || ::pread(w.fd, header.data(), kHeaderSize, 0) != static_cast<ssize_t>(kHeaderSize) ||
      header != std::string(kHeader, kHeaderSize)) {
    ::close(w.fd);
    return Error{path + " is not a Cairn sensor log (header CAIRNLOG1 missing)"};
  }
  const size_t body = w.size - kHeaderSize;
  const size_t lo = kHeaderSize + body * static_cast<size_t>(part) / static_cast<size_t>(parts);
  const size_t hi = kHeaderSize + body * static_cast<size_t>(part + 1) / static_cast<size_t>(parts);
  w.base = lo;
  w.Ensure(hi);
  // Where this part's first record starts.
  size_t off = lo;
  Record rec;
  uint32_t len = 0;
  if (part > 0) {
    const std::string marker(reinterpret_cast<const char*>(&kMagic), 4);
    bool found = false;
    for (size_t at = 0; (at = w.buf.find(marker, at)) != std::string::npos && lo + at < hi; ++at) {
      w.EnsureRecord(lo + at);
      if (CheckRecordAt(w.buf, at, 0, false, &rec, &len).empty()) {
        off = lo + at;
        found = true;
        break;
      }
    }
    if (!found) off = hi;
  }
  uint64_t last_seq = 0;
  bool can_mark = false;
  while (off < hi) {
    w.EnsureRecord(off);
    const std::string why = CheckRecordAt(w.buf, off - w.base, last_seq, can_mark, &rec, &len);
    if (!why.empty()) {
      out.clean = false;
      out.records.stop_reason = why;
      break;
    }
    if (!out.found) out.found = true, out.first = off, out.first_seq = rec.sample.seq;
    if (rec.is_marker) {
      out.records.marked_failed.emplace_back(rec.sample.seq, std::move(rec.reason));
      out.records.samples.pop_back();
      can_mark = false;
    } else {
      last_seq = rec.sample.seq;
      out.records.samples.push_back(std::move(rec.sample));
      can_mark = true;
    }
    out.records.record_ranges.emplace_back(off, 12 + len);
    off += 12 + len;
    out.end = off;
  }
  out.records.last_seq = last_seq;
  out.records.file_bytes = w.size;
  out.records.good_bytes = out.end;
  out.bytes_read = w.read + kHeaderSize;
  ::close(w.fd);
  return out;
}

Result<std::unique_ptr<SensorLogWriter>> SensorLogWriter::Open(const std::string& path) {
  auto w = std::unique_ptr<SensorLogWriter>(new SensorLogWriter());
  struct stat st {};
  const bool exists = ::stat(path.c_str(), &st) == 0 && st.st_size > 0;
  if (exists) {
    auto r = ReadSensorLog(path);
    if (!r) return r.error();
    if (!r->bad_ranges.empty()) {
      // Unreadable bytes move to <log>.quarantine (each region after a line "offset N length M"),
      // where they can be inspected; the log keeps exactly its good records.
      std::ifstream in(path, std::ios::binary);
      std::stringstream ss;
      ss << in.rdbuf();
      const std::string data = ss.str();
      const int q = ::open((path + ".quarantine").c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
      if (q < 0) {
        return Error{"cannot open " + path + ".quarantine"};
      }
      for (const auto& [at, n] : r->bad_ranges) {
        const std::string head = "offset " + std::to_string(at) + " length " + std::to_string(n) + "\n";
        if (!WriteAll(q, head.data(), head.size()) || !WriteAll(q, data.data() + at, n)) {
          ::close(q);
          return Error{"cannot write " + path + ".quarantine"};
        }
      }
      ::fsync(q);
      ::close(q);
      const bool only_tail = r->bad_ranges.size() == 1 && r->bad_ranges[0].first == r->good_bytes;
      if (only_tail) {
        if (::truncate(path.c_str(), static_cast<off_t>(r->good_bytes)) != 0) {
          return Error{"cannot cut the torn tail of " + path};
        }
      } else {
        // Corruption inside the log: rewrite it from its good records, atomically.
        const std::string tmp = path + ".tmp";
        const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
        bool ok = fd >= 0 && WriteAll(fd, kHeader, kHeaderSize);
        for (const auto& [at, n] : r->record_ranges) ok = ok && WriteAll(fd, data.data() + at, n);
        ok = ok && ::fsync(fd) == 0;
        if (fd >= 0) ::close(fd);
        if (!ok || ::rename(tmp.c_str(), path.c_str()) != 0) {
          return Error{"cannot rewrite " + path + " without its corrupt records"};
        }
      }
    }
    w->last_seq_ = r->last_seq;
  }
  w->fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (w->fd_ < 0) {
    return Error{"cannot open " + path + " for appending"};
  }
  if (!exists && ::write(w->fd_, kHeader, kHeaderSize) != static_cast<ssize_t>(kHeaderSize)) {
    return Error{"cannot write the log header of " + path};
  }
  return w;
}

SensorLogWriter::~SensorLogWriter() {
  if (fd_ >= 0) ::close(fd_);
}

Status SensorLogWriter::Write(const std::string& rec, bool sync) {
  if (!WriteAll(fd_, rec.data(), rec.size())) {
    return Error{"cannot append to the sensor log"};
  }
  if (sync && ::fdatasync(fd_) != 0) {
    return Error{"cannot sync the sensor log"};
  }
  return Status();
}

Status SensorLogWriter::Sync() {
  if (::fdatasync(fd_) != 0) return Error{"cannot sync the sensor log"};
  return Status();
}

Status SensorLogWriter::Append(const SensorSample& s, bool sync) {
  if (s.seq <= last_seq_) {
    return Error{"sequence numbers must increase (" + std::to_string(s.seq) + " after " + std::to_string(last_seq_) + ")"};
  }
  CAIRN_RETURN_IF_ERROR(Write(EncodeRecord(s), sync));
  last_seq_ = s.seq;
  can_mark_ = true;
  return Status();
}

Status SensorLogWriter::MarkFailed(uint64_t seq, const std::string& reason, bool sync) {
  if (!can_mark_ || seq != last_seq_) {
    return Error{"only the sample appended last can be marked failed (seq " + std::to_string(seq) + ", last " +
             std::to_string(last_seq_) + ")"};
  }
  CAIRN_RETURN_IF_ERROR(Write(Frame(MarkerPayload(seq, reason)), sync));
  can_mark_ = false;
  return Status();
}

}  // namespace cairn::services
