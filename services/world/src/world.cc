#include "cairn/services/world.h"

#include <algorithm>

namespace cairn::services {

Status World::SetCraters(std::vector<geometry::Ring> craters, uint64_t version) {
  CAIRN_RETURN_IF_ERROR(planning::ValidateCraters(craters, limits_));
  auto fresh = std::make_shared<const std::vector<geometry::Ring>>(std::move(craters));
  std::lock_guard<std::mutex> lock(mutex_);
  craters_ = std::move(fresh);
  version_ = version;
  cache_.clear();
  return Status();
}

uint64_t World::version() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return version_;
}

std::vector<geometry::Ring> World::craters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return *craters_;
}

std::shared_ptr<const planning::PreparedWorld> World::Prepared(const geometry::GrowthOptions& growth,
                                                              std::chrono::steady_clock::time_point deadline,
                                                              const std::atomic<bool>* cancel) const {
  const Key key(growth.radius, growth.chord_tolerance);
  planning::VisibilityGraphOptions options;
  options.deadline = deadline;
  options.cancel = cancel;
  for (;;) {
    std::shared_ptr<const std::vector<geometry::Ring>> craters;
    std::shared_future<Graph> pending;
    std::promise<Graph> mine;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = cache_.find(key);
      if (it != cache_.end()) return it->second;
      craters = craters_;
      recent_.erase(std::remove(recent_.begin(), recent_.end(), key), recent_.end());
      recent_.insert(recent_.begin(), key);
      if (recent_.size() > 4) recent_.resize(4);
      auto b = building_.find(key);
      if (b != building_.end() && b->second.craters == craters) {
        pending = b->second.graph;
      } else {
        building_[key] = {craters, mine.get_future().share()};
      }
    }
    if (pending.valid()) {
      // Someone else builds this graph: wait for it until our own deadline.
      if (pending.wait_until(deadline) != std::future_status::ready) {
        planning::VisibilityGraphOptions late = options;
        late.deadline = std::chrono::steady_clock::time_point::min();  // an empty graph that says TIMEOUT
        return std::make_shared<const planning::PreparedWorld>(std::vector<geometry::Ring>{}, growth, late);
      }
      Graph built = pending.get();
      if (built->graph().complete() || std::chrono::steady_clock::now() > deadline) return built;
      continue;  // that builder ran out of its (shorter) time; we still have some: build ourselves
    }
    // Build outside the lock.
    Graph built = std::make_shared<const planning::PreparedWorld>(*craters, growth, options);
    std::lock_guard<std::mutex> lock(mutex_);
    auto b = building_.find(key);
    if (b != building_.end() && b->second.craters == craters) building_.erase(b);
    mine.set_value(built);
    if (built->graph().complete() && craters_ == craters) {  // not stale: the set is still current
      if (cache_.size() >= 16) cache_.clear();
      cache_.emplace(key, built);
    }
    return built;
  }
}

void World::PrepareRecent(const std::atomic<bool>* cancel) const {
  std::vector<Key> keys;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    keys = recent_;
  }
  for (const auto& [radius, chord] : keys) {
    if (cancel && cancel->load()) return;
    Prepared({radius, chord}, std::chrono::steady_clock::time_point::max(), cancel);
  }
}

void World::UpdateMovingObstacle(const MovingObstacleMsg& obstacle) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (moving_.size() >= 10000 && !moving_.count(obstacle.id)) return;
  moving_[obstacle.id] = obstacle;
}

std::vector<MovingObstacleMsg> World::moving_obstacles() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<MovingObstacleMsg> out;
  for (const auto& [id, m] : moving_) out.push_back(m);
  return out;
}

}  // namespace cairn::services
