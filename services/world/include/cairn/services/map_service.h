#pragma once
// cairnd's world map: every accepted sensor sample is validated, numbered, appended to the sensor
// log (fdatasync) and only then applied and acknowledged; snapshots (map + crater layer + the last
// applied sequence number) are written atomically (temporary file, fsync, rename, fsync of the
// directory). At start-up the last snapshot is loaded and the log after it replayed, so a map
// survives kill -9. Readers hold a shared lock: they never see a half-applied sample.
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <shared_mutex>
#include <string>
#include <utility>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/perception/world_model.h"
#include "cairn/services/map_messages.h"  // IngestCountsMsg
#include "cairn/services/regions.h"
#include "cairn/services/sensor_log.h"

namespace cairn::services {

class MapService {
 public:
  struct Options {
    std::string data_dir;        // empty: in memory only (no log, no snapshots)
    double resolution = 0.1;
    int snapshot_every = 100;    // samples between snapshots (0: never)
    bool sync = true;            // fdatasync every record before acknowledging
    /// Tests only: called before each sample is applied; an exception it throws is an apply
    /// failure (the sample stays logged, marked failed). Faults that real input cannot be made to
    /// cause on demand (allocation failure inside OctoMap).
    std::function<void(const SensorSample&)> inject_apply_fault;
    /// A shard of a sharded world (docs/scale.md): the map keeps only the tiles of region
    /// `shard` of `regions` (its resolution must be the map's). Samples are logged whole, so a
    /// log can be replayed under another table.
    std::optional<RegionTable> regions;
    int shard = -1;
  };

  /// Creates the directory if needed and recovers its snapshot + log.
  static Result<std::unique_ptr<MapService>> Open(const Options& options);

  /// Validates, logs, applies. Returns the sample's sequence number, or an error (map unchanged).
  Result<uint64_t> Accept(SensorSample sample);

  /// Runs f(const WorldModel&) under the shared lock.
  template <typename F>
  auto Read(F&& f) const {
    std::shared_lock<std::shared_mutex> lock(mutex_);
    return f(map_);
  }

  /// Voxels changed since the last call (exclusive lock).
  std::vector<perception::VoxelChange> TakeChanges();
  uint64_t last_seq() const;
  /// Records replayed from the log after the snapshot at start-up (not those in the snapshot).
  int recovered_samples() const { return recovered_; }
  /// The last sequence number the start-up snapshot holds (0: none).
  uint64_t snapshot_seq() const { return snapshot_seq_; }
  /// Log records skipped at start-up: invalid under today's limits, failed to apply, or marked
  /// in the log as having failed to apply when live.
  int skipped_samples() const { return skipped_; }
  /// Bytes of the log found unreadable at start-up and moved to <log>.quarantine.
  size_t quarantined_bytes() const { return quarantined_bytes_; }
  Status Snapshot();
  /// The crater set last fused into the map (cairn/world/craters, through the log) and its
  /// version; version 0 when no set with a version was logged. cairnd installs it for planning
  /// at start-up, so the planner, the map and the version agree after a restart.
  struct CraterSet {
    std::vector<geometry::Ring> craters;
    uint64_t version = 0;
  };
  CraterSet crater_set() const;
  /// Whether this map owns the voxel holding p_W (always, unless it is a shard).
  bool Owns(const Eigen::Vector3d& p_W) const;
  bool sharded() const { return options_.regions.has_value(); }
  std::string log_path() const;
  /// What a source that feeds the map without acknowledgements (the ROS 2 topics) received and
  /// what became of it: the `stats` map query lists it. Replaces the entry of counts.source.
  void ReportIngest(const IngestCountsMsg& counts);
  std::vector<IngestCountsMsg> ingest_counts() const;

 private:
  Status Apply(const SensorSample& s);
  const RegionTable* Regions() const { return options_.regions ? &*options_.regions : nullptr; }
  MapService(const Options& o) : options_(o), map_(o.resolution) {}
  Options options_;
  mutable std::shared_mutex mutex_;
  perception::WorldModel map_;
  std::unique_ptr<SensorLogWriter> log_;
  uint64_t seq_ = 0;
  uint64_t crater_version_ = 0;
  uint64_t snapshot_seq_ = 0;
  int since_snapshot_ = 0;
  int recovered_ = 0;
  int skipped_ = 0;
  size_t quarantined_bytes_ = 0;
  mutable std::mutex ingest_mutex_;  // guards ingest_ alone: reports never wait for the map
  std::vector<IngestCountsMsg> ingest_;
};

/// Offline: applies every good record of a log to a fresh map (`cairn build-map`).
struct LogBuildResult {
  int applied = 0;
  int skipped = 0;          // records invalid under today's limits, failed to apply, or marked failed
  /// The first kMaxNamedSkips skipped records: sequence number and why.
  static constexpr size_t kMaxNamedSkips = 20;
  std::vector<std::pair<uint64_t, std::string>> skipped_records;
  std::string stop_reason;  // the first torn/corrupt record met (the build read on past it)
  int unreadable_regions = 0;
  size_t unreadable_bytes = 0;
  size_t good_bytes = 0, file_bytes = 0;
};
Result<LogBuildResult> BuildMapFromLog(const std::string& path, perception::WorldModel* map,
                                              const std::function<void(int, int)>& progress);

}  // namespace cairn::services
