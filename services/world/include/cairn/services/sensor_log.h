#pragma once
// Cairn's sensor log: an append-only file of the sensor samples the world model accepted, in the
// order it applied them (docs/world_model.md). Crash-tolerant: every record carries its length
// and a CRC-32, a reader stops cleanly at the first torn or corrupt record and says where, and a
// writer appending after a crash first cuts the file back to its last good record.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/perception/world_model.h"
#include "cairn/services/regions.h"
#include "cairn/services/sensor_samples.h"

namespace cairn::services {

/// Applies a (valid) sample to the map with the sensor models of docs/world_model.md. With a
/// region table, only the codes of region `shard`'s tiles (a sharded cairnd, docs/scale.md);
/// crater sets are applied whole (every shard keeps the crater layer).
void ApplySample(const SensorSample& s, perception::WorldModel* map, const RegionTable* regions = nullptr,
                 int shard = -1);
/// The tree update ApplySample makes of a cloud, sonar or skin sample, computed without touching
/// the map (so another MPI rank can compute it); nullopt for a crater set (a layer, not an
/// update) and for a cloud the map refuses.
std::optional<perception::VoxelUpdate> SampleUpdate(const SensorSample& s, const perception::WorldModel& map);
/// ApplySample that reports instead of throwing (allocation failure, a library's exception).
Status TryApplySample(const SensorSample& s, perception::WorldModel* map, const RegionTable* regions = nullptr,
                      int shard = -1);

std::string EncodeRecord(const SensorSample& s);
/// Inverse of EncodeRecord (checks marker, length and CRC).
std::optional<SensorSample> DecodeRecord(const std::string& record);

class SensorLogWriter {
 public:
  /// Opens for appending (creating the file with its header). Unreadable regions are moved to
  /// `<path>.quarantine` first: a torn tail is cut; corruption inside the log makes it rewritten
  /// (atomically) from its good records.
  static Result<std::unique_ptr<SensorLogWriter>> Open(const std::string& path);
  ~SensorLogWriter();
  /// Appends and, with `sync`, fdatasyncs before returning (the acknowledgement point).
  Status Append(const SensorSample& s, bool sync);
  /// Appends a failure marker for the sample appended last (`seq`): it was logged but could not
  /// be applied, so replay skips it rather than trying it again.
  Status MarkFailed(uint64_t seq, const std::string& reason, bool sync);
  /// fdatasync of what was appended without `sync`.
  Status Sync();
  uint64_t last_seq() const { return last_seq_; }

 private:
  Status Write(const std::string& record, bool sync);
  int fd_ = -1;
  uint64_t last_seq_ = 0;
  bool can_mark_ = false;
};

struct LogReadResult {
  std::vector<SensorSample> samples;  // to replay: every good sample record that no marker follows
  /// (seq, why) of every sample marked as failed to apply when it was live; not in `samples`.
  std::vector<std::pair<uint64_t, std::string>> marked_failed;
  uint64_t last_seq = 0;  // of the last good sample record, marked or not
  std::vector<std::pair<size_t, size_t>> record_ranges;  // (offset, length) of each good record
  /// (offset, length) of each unreadable region; the reader resynchronises after it on the next
  /// whole record, so a corrupt record never hides the good ones behind it. A last region that
  /// runs to the end of the file is a torn tail.
  std::vector<std::pair<size_t, size_t>> bad_ranges;
  size_t good_bytes = 0;  // offset after the last good record
  size_t file_bytes = 0;
  std::string stop_reason;  // the first problem met; empty: every byte was a good record
};

/// Reads every good record (reported, not an exception), past corrupt ones.
Result<LogReadResult> ReadSensorLog(const std::string& path);

/// One of `parts` equal byte ranges of a log, for readers that split it (`cairn build-map
/// --mpi`): the records whose first byte lies in the range (the first part starts after the
/// header; another starts at the first whole, CRC-clean sample record in its range), read
/// without touching the rest of the file except the tail of its last record. Parts that chain —
/// the first starts at the header's end, each next one where the one before ended, the last ends
/// at the file's end, sequence numbers rise across them and every part is clean — hold exactly
/// ReadSensorLog's records, in order. A damaged log does not chain (a corrupt record makes its
/// part unclean; a part cannot start on a failure marker): read it whole then.
struct LogPart {
  LogReadResult records;      // samples and marked_failed of this part only; offsets absolute
  bool found = false;         // a record starts in this part
  size_t first = 0, end = 0;  // offset of its first record, offset after its last
  uint64_t first_seq = 0;
  bool clean = true;          // every record from `first` to the range's end was good
  size_t file_bytes = 0, bytes_read = 0;
};
Result<LogPart> ReadSensorLogPart(const std::string& path, int part, int parts);

}  // namespace cairn::services
