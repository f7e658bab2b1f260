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
  for (const auto& s : r->samples) {
    if (!ValidateSample(s, map->resolution()).ok() || !TryApplySample(s, map).ok()) {
      ++out.skipped;  // the same records cairnd skips at replay
      continue;
    }
    ++out.applied;
    if (progress) progress(out.applied, total);
  }
  out.skipped += static_cast<int>(r->marked_failed.size());  // marked as failed when live
  out.stop_reason = r->stop_reason;
  out.unreadable_regions = static_cast<int>(r->bad_ranges.size());
  for (const auto& [at, n] : r->bad_ranges) out.unreadable_bytes += n;
  out.good_bytes = r->good_bytes;
  out.file_bytes = r->file_bytes;
  return out;
}

}  // namespace cairn::services
