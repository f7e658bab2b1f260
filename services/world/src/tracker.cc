#include "cairn/services/tracker.h"

#include <cmath>
#include <vector>

namespace cairn::services {

Result<std::optional<TrackMsg>> Tracker::Add(const std::string& id, double t, const Eigen::Vector3d& p) {
  if (!std::isfinite(t) || !p.allFinite()) {
    return Error{"track point for '" + id + "' is not finite"};
  }
  if (id.empty() || id.size() > 256) {
    return Error{"object_id must have 1 to 256 characters"};
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (points_.size() > 10000 && !points_.count(id)) {
    return Error{"too many tracked objects"};
  }
  auto& q = points_[id];
  if (!q.empty() && !(t > q.back().t)) {
    return Error{"track point for '" + id + "' is not later than the previous one"};
  }
  q.push_back({t, p});
  if (q.size() > kWindow) q.pop_front();
  if (q.size() < kMinSamples) return std::optional<TrackMsg>();
  const std::vector<perception::TrackSample> samples(q.begin(), q.end());
  auto prediction = perception::PredictTrack(samples, 0.0, window_);
  if (!prediction) return prediction.error();
  TrackMsg m;
  m.object_id = id;
  m.t = t;
  m.position = prediction->position;
  m.velocity = prediction->velocity;
  m.curvature = prediction->curvature;
  m.s0 = prediction->s0;
  m.sigma = prediction->sigma;
  m.samples = static_cast<int>(q.size());
  return std::optional<TrackMsg>(std::move(m));
}

}  // namespace cairn::services
