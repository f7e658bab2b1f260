#pragma once
// The service's world state: the current crater set and, per robot radius, its prepared
// visibility graph. Writers replace the crater set atomically; queries hold an immutable
// snapshot, so a query never sees a half-applied update and a rejected update changes nothing.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/planning/path_planner.h"
#include "cairn/services/path_messages.h"

namespace cairn::services {

class World {
 public:
  explicit World(planning::PlanningLimits limits = {}) : limits_(limits) {}

  /// Validates and installs a new crater set. On error the previous set stays in place.
  Status SetCraters(std::vector<geometry::Ring> craters, uint64_t version);

  uint64_t version() const;
  std::vector<geometry::Ring> craters() const;
  const planning::PlanningLimits& limits() const { return limits_; }

  /// The prepared graph for the current crater set and these growth options (built on first use
  /// and cached; the snapshot stays valid even if the crater set is replaced meanwhile). While
  /// another caller (or PrepareRecent) builds the same graph, this one waits for it instead of
  /// building it twice. A build that passes `deadline` is returned (its queries answer TIMEOUT)
  /// but not cached.
  std::shared_ptr<const planning::PreparedWorld> Prepared(
      const geometry::GrowthOptions& growth,
      std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max(),
      const std::atomic<bool>* cancel = nullptr) const;

  /// Builds, for the current crater set, the graphs of the growth options that queries used on
  /// the previous sets (at most four, most recent first). cairnd runs this on its own thread
  /// after installing a set, so building the world for a new set happens off the query path.
  void PrepareRecent(const std::atomic<bool>* cancel) const;

  /// Moving obstacles (tracks): the latest estimate per id replaces the previous one.
  void UpdateMovingObstacle(const MovingObstacleMsg& obstacle);
  std::vector<MovingObstacleMsg> moving_obstacles() const;

 private:
  planning::PlanningLimits limits_;
  mutable std::mutex mutex_;
  uint64_t version_ = 0;
  std::shared_ptr<const std::vector<geometry::Ring>> craters_ =
      std::make_shared<std::vector<geometry::Ring>>();
  using Key = std::pair<double, double>;  // (radius, chord tolerance)
  using Graph = std::shared_ptr<const planning::PreparedWorld>;
  // A cache, not state: logically const queries fill it.
  mutable std::map<Key, Graph> cache_;
  struct Pending {
    std::shared_ptr<const std::vector<geometry::Ring>> craters;
    std::shared_future<Graph> graph;
  };
  mutable std::map<Key, Pending> building_;
  mutable std::vector<Key> recent_;  // growth options used, most recent first
  std::map<std::string, MovingObstacleMsg> moving_;
};

}  // namespace cairn::services
