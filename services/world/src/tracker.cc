#include "cairn/services/tracker.h"

#include <cmath>
#include <vector>

namespace cairn::services {

std::optional<TrackMsg> Tracker::Add(const std::string& id, double t, const Eigen::Vector3d& p,
                                     std::string* error) {
  if (!std::isfinite(t) || !p.allFinite()) {
    *error = "track point for '" + id + "' is not finite";
    return std::nullopt;
  }
  if (id.empty() || id.size() > 256) {
    *error = "object_id must have 1 to 256 characters";
    return std::nullopt;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (points_.size() > 10000 && !points_.count(id)) {
    *error = "too many tracked objects";
    return std::nullopt;
  }
  auto& q = points_[id];
  if (!q.empty() && !(t > q.back().t)) {
    *error = "track point for '" + id + "' is not later than the previous one";
    return std::nullopt;
  }
  q.push_back({t, p});
  if (q.size() > kWindow) q.pop_front();
  if (q.size() < kMinSamples) return std::nullopt;
  const std::vector<perception::TrackSample> samples(q.begin(), q.end());
  auto prediction = perception::PredictTrack(samples, 0.0, window_, error);
  if (!prediction) return std::nullopt;
  TrackMsg m;
  m.object_id = id;
  m.t = t;
  m.position = prediction->position;
  m.velocity = prediction->velocity;
  m.curvature = prediction->curvature;
  m.s0 = prediction->s0;
  m.sigma = prediction->sigma;
  m.samples = static_cast<int>(q.size());
  return m;
}

}  // namespace cairn::services
