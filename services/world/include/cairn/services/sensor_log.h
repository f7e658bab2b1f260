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
#include <vector>

#include "cairn/perception/world_model.h"
#include "cairn/services/sensor_samples.h"

namespace cairn::services {

/// Applies a (valid) sample to the map with the sensor models of docs/world_model.md.
void ApplySample(const SensorSample& s, perception::WorldModel* map);
/// ApplySample that reports instead of throwing (allocation failure, a library's exception).
bool TryApplySample(const SensorSample& s, perception::WorldModel* map, std::string* error);

std::string EncodeRecord(const SensorSample& s);
/// Inverse of EncodeRecord (checks marker, length and CRC).
std::optional<SensorSample> DecodeRecord(const std::string& record);

class SensorLogWriter {
 public:
  /// Opens for appending (creating the file with its header); a torn tail is truncated first.
  static std::unique_ptr<SensorLogWriter> Open(const std::string& path, std::string* error);
  ~SensorLogWriter();
  /// Appends and, with `sync`, fdatasyncs before returning (the acknowledgement point).
  bool Append(const SensorSample& s, bool sync, std::string* error);
  uint64_t last_seq() const { return last_seq_; }

 private:
  int fd_ = -1;
  uint64_t last_seq_ = 0;
};

struct LogReadResult {
  std::vector<SensorSample> samples;
  size_t good_bytes = 0;  // offset after the last good record
  size_t file_bytes = 0;
  std::string stop_reason;  // empty: clean end of file
};

/// Reads every good record; stops at the first bad one (reported, not an exception).
std::optional<LogReadResult> ReadSensorLog(const std::string& path, std::string* error);

}  // namespace cairn::services
