#pragma once
// Tracks of moving objects kept by cairnd: triangulated points per object in, filtered tracks out
// (Allen et al. 1991 filter chain, perception::PredictTrack).
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <string>

#include "cairn/common/result.h"
#include "cairn/perception/arc_length_filter.h"

namespace cairn::services {

struct TrackMsg {
  std::string object_id;
  double t = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero(), velocity = Eigen::Vector3d::Zero();
  double curvature = 0, s0 = 0, sigma = 0;
  int samples = 0;
};

class Tracker {
 public:
  /// Adds a point; returns the updated track once the object has `min_samples` points (nullopt
  /// before), or an error (non-finite point, time not after the object's last one). Thread-safe.
  Result<std::optional<TrackMsg>> Add(const std::string& object_id, double t, const Eigen::Vector3d& p);

  static constexpr size_t kWindow = 120;  // 2 s at 60 Hz
  static constexpr size_t kMinSamples = 10;

 private:
  std::mutex mutex_;
  std::map<std::string, std::deque<perception::TrackSample>> points_;
  perception::KaiserWindow window_ = perception::DesignKaiser(30, 0.05);
};

}  // namespace cairn::services
