#include "cairn/services/world.h"

namespace cairn::services {

std::optional<std::string> World::SetCraters(std::vector<geometry::Ring> craters, uint64_t version) {
  if (auto error = planning::ValidateCraters(craters, limits_)) return error;
  auto fresh = std::make_shared<const std::vector<geometry::Ring>>(std::move(craters));
  std::lock_guard<std::mutex> lock(mutex_);
  craters_ = std::move(fresh);
  version_ = version;
  cache_.clear();
  return std::nullopt;
}

uint64_t World::version() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return version_;
}

std::vector<geometry::Ring> World::craters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return *craters_;
}

std::shared_ptr<const planning::PreparedWorld> World::Prepared(
    const geometry::GrowthOptions& growth, std::chrono::steady_clock::time_point deadline) const {
  std::shared_ptr<const std::vector<geometry::Ring>> craters;
  const auto key = std::make_pair(growth.radius, growth.chord_tolerance);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = cache_.find(key);
    if (it != cache_.end()) return it->second;
    craters = craters_;
  }
  // Build outside the lock; two racing builders just build the same thing twice.
  planning::VisibilityGraphOptions options;
  options.deadline = deadline;
  auto prepared = std::make_shared<const planning::PreparedWorld>(*craters, growth, options);
  if (!prepared->graph().complete()) return prepared;
  std::lock_guard<std::mutex> lock(mutex_);
  if (craters_ != craters) return prepared;  // crater set replaced meanwhile: don't cache stale
  if (cache_.size() >= 16) cache_.clear();
  cache_.emplace(key, prepared);
  return prepared;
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
