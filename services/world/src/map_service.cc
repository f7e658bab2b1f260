#include "cairn/services/map_service.h"

#include "cairn/geometry/polygon.h"

#include <fcntl.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

#include <spdlog/spdlog.h>

namespace cairn::services {
namespace {

namespace fs = std::filesystem;

Status WriteFileAtomically(const std::string& path, const std::string& bytes) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    return Error{"cannot create " + tmp};
  }
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n <= 0) {
      ::close(fd);
      return Error{"cannot write " + tmp};
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    return Error{"cannot sync " + tmp};
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    return Error{"cannot rename " + tmp + " to " + path};
  }
  const int dir = ::open(fs::path(path).parent_path().c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
  return Status();
}

// Snapshot file: "CAIRNSNAP1\n", u64 seq, u32 .ot length, .ot bytes, then the crater layer as a
// log record (or nothing).
constexpr char kSnapHeader[] = "CAIRNSNAP1\n";

std::string SnapshotBytes(const perception::WorldModel& map, uint64_t seq, uint64_t crater_version) {
  std::string out(kSnapHeader, 11);
  out.append(reinterpret_cast<const char*>(&seq), 8);
  const std::string ot = map.FullBytes();
  const uint32_t n = static_cast<uint32_t>(ot.size());
  out.append(reinterpret_cast<const char*>(&n), 4);
  out += ot;
  SensorSample craters;
  craters.kind = SampleKind::kCraters;
  craters.seq = seq == 0 ? 1 : seq;
  craters.craters = {map.craters(), map.crater_depth(), crater_version};
  out += EncodeRecord(craters);
  return out;
}

}  // namespace

std::string MapService::log_path() const { return options_.data_dir + "/sensors.cairnlog"; }

void MapService::ReportIngest(const IngestCountsMsg& counts) {
  std::lock_guard<std::mutex> hold(ingest_mutex_);
  for (auto& c : ingest_)
    if (c.source == counts.source) {
      c = counts;
      return;
    }
  ingest_.push_back(counts);
}

std::vector<IngestCountsMsg> MapService::ingest_counts() const {
  std::lock_guard<std::mutex> hold(ingest_mutex_);
  return ingest_;
}

Result<std::unique_ptr<MapService>> MapService::Open(const Options& o) {
  if (!(o.resolution > 0.001 && o.resolution < 100)) {
    return Error{"map resolution must be in (0.001, 100) m, got " + geometry::FullPrecision(o.resolution)};
  }
  if (o.regions) {
    if (o.shard < 0 || o.shard >= static_cast<int>(o.regions->regions().size()))
      return Error{"shard index " + std::to_string(o.shard) + " is not a region of the table"};
    if (o.regions->resolution() != o.resolution)
      return Error{"the region table's resolution " + geometry::FullPrecision(o.regions->resolution()) +
                   " m differs from the map's " + geometry::FullPrecision(o.resolution) + " m"};
  }
  auto m = std::unique_ptr<MapService>(new MapService(o));
  // A shard keeps the crater columns of its own region only, as it keeps its own tiles.
  const auto own_columns = [&o](perception::WorldModel& map) {
    if (o.regions)
      map.SetCraterColumnOwner([table = *o.regions, shard = o.shard](const Eigen::Vector3d& p) {
        return table.OwnerOfPoint(p) == shard;
      });
  };
  own_columns(m->map_);
  if (o.data_dir.empty()) {
    m->map_.EnableChangeTracking(true);
    return m;
  }
  std::error_code ec;
  fs::create_directories(o.data_dir, ec);
  const std::string snap = o.data_dir + "/snapshot.bin";
  if (fs::exists(snap)) {
    std::ifstream in(snap, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string b = ss.str();
    uint64_t seq = 0;
    uint32_t n = 0;
    if (b.size() < 23 || b.compare(0, 11, kSnapHeader) != 0) {
      return Error{snap + " is not a Cairn snapshot"};
    }
    std::memcpy(&seq, b.data() + 11, 8);
    std::memcpy(&n, b.data() + 19, 4);
    if (b.size() < 23 + static_cast<size_t>(n)) {
      return Error{snap + " is truncated"};
    }
    auto map = perception::WorldModel::FromFullBytes(b.substr(23, n));
    if (!map) return map.error();
    if (map->resolution() != o.resolution) {
      return Error{"snapshot resolution " + geometry::FullPrecision(map->resolution()) + " differs from --resolution"};
    }
    m->map_ = std::move(*map);
    own_columns(m->map_);
    // The crater layer follows the tree as one log record.
    if (auto craters = DecodeRecord(b.substr(23 + n))) {
      m->map_.RestoreCraterLayer(craters->craters.craters, craters->craters.depth);
      m->crater_version_ = craters->craters.version;
    }
    m->seq_ = seq;
    m->snapshot_seq_ = seq;
  }
  if (fs::exists(m->log_path())) {
    auto r = ReadSensorLog(m->log_path());
    if (!r) return r.error();
    const uint64_t snapshot_seq = m->seq_;
    for (const auto& s : r->samples) {
      if (s.seq <= snapshot_seq) continue;
      m->seq_ = s.seq;
      // Replay re-validates: a record that is invalid or fails to apply is skipped, never a
      // reason for the restart to fail.
      Status applied = ValidateSample(s, o.resolution);
      if (applied.ok()) applied = TryApplySample(s, &m->map_, m->Regions(), o.shard);
      if (applied.ok()) {
        ++m->recovered_;
        if (s.kind == SampleKind::kCraters) m->crater_version_ = s.craters.version;
        continue;
      }
      ++m->skipped_;
      spdlog::warn("{}: record seq {} skipped at replay: {}", m->log_path(), s.seq, applied.message());
    }
    for (const auto& [seq, why] : r->marked_failed) {
      if (seq <= snapshot_seq) continue;
      ++m->skipped_;
      spdlog::warn("{}: record seq {} skipped at replay: it failed to apply when live ({})", m->log_path(), seq, why);
    }
    m->seq_ = std::max(m->seq_, r->last_seq);
    for (const auto& [at, n] : r->bad_ranges) m->quarantined_bytes_ += n;
    if (!r->bad_ranges.empty())
      spdlog::warn("{}: {} unreadable region(s), {} bytes, moved to {}.quarantine ({}); {} good records kept",
                   m->log_path(), r->bad_ranges.size(), m->quarantined_bytes_, m->log_path(), r->stop_reason,
                   r->samples.size());
  }
  auto log = SensorLogWriter::Open(m->log_path());
  if (!log) return log.error();
  m->log_ = std::move(*log);
  m->seq_ = std::max(m->seq_, m->log_->last_seq());
  m->map_.EnableChangeTracking(true);  // cairn/world/map_updates
  return m;
}

Result<uint64_t> MapService::Accept(SensorSample s) {
  CAIRN_RETURN_IF_ERROR(ValidateSample(s, options_.resolution));
  std::unique_lock<std::shared_mutex> lock(mutex_);
  s.seq = seq_ + 1;
  if (log_) CAIRN_RETURN_IF_ERROR(log_->Append(s, options_.sync));
  seq_ = s.seq;  // logged: the sequence number is used even if applying fails
  if (Status applied = Apply(s); !applied.ok()) {
    // Marked in the log, so a restart skips it instead of meeting the same failure at replay.
    if (!log_) return applied.error();
    Status marked = log_->MarkFailed(s.seq, applied.message(), options_.sync);
    return marked.ok() ? applied.error() : Error{applied.message() + "; " + marked.message()};
  }
  if (s.kind == SampleKind::kCraters) crater_version_ = s.craters.version;
  if (options_.snapshot_every > 0 && log_ && ++since_snapshot_ >= options_.snapshot_every) {
    since_snapshot_ = 0;
    // Best effort: the log alone can rebuild the map; a failed snapshot only costs replay time.
    static_cast<void>(WriteFileAtomically(options_.data_dir + "/snapshot.bin", SnapshotBytes(map_, seq_, crater_version_)));
  }
  return seq_;
}

Status MapService::Apply(const SensorSample& s) {
  if (options_.inject_apply_fault) {
    try {
      options_.inject_apply_fault(s);
    } catch (const std::exception& e) {
      return Error{std::string("sample could not be applied: ") + e.what()};
    }
  }
  return TryApplySample(s, &map_, Regions(), options_.shard);
}

bool MapService::Owns(const Eigen::Vector3d& p_W) const {
  return !options_.regions || options_.regions->OwnerOfPoint(p_W) == options_.shard;
}

std::vector<perception::VoxelChange> MapService::TakeChanges() {
  std::unique_lock<std::shared_mutex> lock(mutex_);
  return map_.TakeChanges();
}

MapService::CraterSet MapService::crater_set() const {
  std::shared_lock<std::shared_mutex> lock(mutex_);
  return {map_.craters(), crater_version_};
}

uint64_t MapService::last_seq() const {
  std::shared_lock<std::shared_mutex> lock(mutex_);
  return seq_;
}

Status MapService::Snapshot() {
  if (options_.data_dir.empty()) {
    return Error{"no data directory"};
  }
  std::shared_lock<std::shared_mutex> lock(mutex_);
  return WriteFileAtomically(options_.data_dir + "/snapshot.bin", SnapshotBytes(map_, seq_, crater_version_));
}

}  // namespace cairn::services
