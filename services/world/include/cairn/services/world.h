#pragma once
// The service's world state: the current crater set and, per robot radius, its prepared
// visibility graph. Writers replace the crater set atomically; queries hold an immutable
// snapshot, so a query never sees a half-applied update and a rejected update changes nothing.
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "cairn/planning/path_planner.h"
#include "cairn/services/path_messages.h"

namespace cairn::services {

class World {
 public:
  explicit World(planning::PlanningLimits limits = {}) : limits_(limits) {}

  /// Validates and installs a new crater set. On error the previous set stays in place.
  std::optional<std::string> SetCraters(std::vector<geometry::Ring> craters, uint64_t version);

  uint64_t version() const;
  std::vector<geometry::Ring> craters() const;
  const planning::PlanningLimits& limits() const { return limits_; }

  /// The prepared graph for the current crater set and these growth options (built on first use
  /// and cached; the snapshot stays valid even if the crater set is replaced meanwhile). A build
  /// that passes `deadline` is returned (its queries answer TIMEOUT) but not cached.
  std::shared_ptr<const planning::PreparedWorld> Prepared(
      const geometry::GrowthOptions& growth,
      std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max()) const;

  /// Moving obstacles (tracks): the latest estimate per id replaces the previous one.
  void UpdateMovingObstacle(const MovingObstacleMsg& obstacle);
  std::vector<MovingObstacleMsg> moving_obstacles() const;

 private:
  planning::PlanningLimits limits_;
  mutable std::mutex mutex_;
  uint64_t version_ = 0;
  std::shared_ptr<const std::vector<geometry::Ring>> craters_ =
      std::make_shared<std::vector<geometry::Ring>>();
  // A cache, not state: logically const queries fill it.
  mutable std::map<std::pair<double, double>, std::shared_ptr<const planning::PreparedWorld>> cache_;
  std::map<std::string, MovingObstacleMsg> moving_;
};

}  // namespace cairn::services
