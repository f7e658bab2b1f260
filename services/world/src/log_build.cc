// `cairn build-map` of a Cairn sensor log. Apart from map_service.cc so that the map-building
// front (`cairn`) does not link spdlog, which cairnd's map service logs with: every shared
// library costs a map build its loading and relocation at start.
#include "cairn/services/map_service.h"
#include "cairn/services/sensor_log.h"

namespace cairn::services {

Result<LogBuildResult> BuildMapFromLog(const std::string& path, perception::WorldModel* map,
                                              const std::function<void(int, int)>& progress) {
  auto r = ReadSensorLog(path);
  if (!r) return r.error();
  LogBuildResult out;
  const int total = static_cast<int>(r->samples.size());
  auto skip = [&](uint64_t seq, const std::string& why) {
    ++out.skipped;  // the same records cairnd skips at replay
    if (out.skipped_records.size() < LogBuildResult::kMaxNamedSkips) out.skipped_records.emplace_back(seq, why);
  };
  for (const auto& s : r->samples) {
    Status usable = ValidateSample(s, map->resolution());
    if (usable.ok()) usable = TryApplySample(s, map);
    if (!usable.ok()) {
      skip(s.seq, usable.message());
      continue;
    }
    ++out.applied;
    if (progress) progress(out.applied, total);
  }
  for (const auto& [seq, why] : r->marked_failed) skip(seq, "it failed to apply when live (" + why + ")");
  out.stop_reason = r->stop_reason;
  out.unreadable_regions = static_cast<int>(r->bad_ranges.size());
  for (const auto& [at, n] : r->bad_ranges) out.unreadable_bytes += n;
  out.good_bytes = r->good_bytes;
  out.file_bytes = r->file_bytes;
  return out;
}

}  // namespace cairn::services
