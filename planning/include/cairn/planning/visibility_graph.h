#pragma once
// Reduced visibility graph among grown obstacles, searched with A* (Crane & Nease 2A/1,
// "Off-line path planning"): the cost of a candidate move-to point is the distance travelled to
// reach it plus the straight-line distance to the goal, and the search stops as soon as the goal
// can be reached directly by a straight segment. Because that straight-line heuristic is exact
// for a directly visible goal, the stopping rule keeps A*'s optimality: when node n is popped
// with the smallest f and sees the goal, no path can be shorter than g(n) + |n goal| = f(n).
#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cairn/planning/obstacle_map.h"
#include "cairn/common/query_status.h"

namespace cairn::planning {

struct PathResult {
  QueryStatus status = QueryStatus::kInvalidRequest;
  std::string message;
  std::vector<Vec2> path;  // start ... goal when status is kOk
  double length = 0.0;
  int expanded_nodes = 0;
  double planning_time = 0.0;  // a sampling planner's wall time [s]; 0 for the visibility graph
};

/// The statuses every planner gives before planning: INVALID_REQUEST for a non-finite start or
/// goal, START_IN_COLLISION / GOAL_IN_COLLISION for one strictly inside a grown obstacle; nullopt
/// when both are free points of `map`.
std::optional<PathResult> CheckEndpoints(const ObstacleMap& map, Vec2 start, Vec2 goal);

struct VisibilityGraphOptions {
  /// Threads used to build the graph (0 = hardware concurrency).
  int threads = 0;
  /// The build stops at this time (checked once per graph row) and the graph answers every query
  /// with TIMEOUT: the pair loop is quadratic in convex vertices (about 12 s for 97,000 on two
  /// cores), so a served request bounds it by time rather than by a vertex count that would
  /// forbid large offline benchmarks.
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  /// Set by another thread to stop the build the same way (cairnd's shutdown).
  const std::atomic<bool>* cancel = nullptr;
  /// Skip the grid walk for candidate pairs an already-met obstacle edge is known to block (each
  /// skip confirmed by the exact edge predicate): the same graph, fewer walks. Off only to
  /// compare against.
  bool occlusion_culling = true;
};

class VisibilityGraph {
 public:
  /// Builds the graph once for a crater set; queries only link start and goal.
  explicit VisibilityGraph(ObstacleMap map, VisibilityGraphOptions options = {});

  const ObstacleMap& map() const { return map_; }
  int num_nodes() const { return static_cast<int>(nodes_.size()); }
  int num_edges() const { return static_cast<int>(adjacency_.size() / 2); }
  /// Obstacle-vertex index of graph node k.
  int node_vertex(int k) const { return nodes_[k]; }
  /// Undirected edges as pairs of obstacle-vertex indices (for rendering).
  std::vector<std::pair<int, int>> Edges() const;

  /// False when the build passed its deadline; Query then returns kTimeout.
  bool complete() const { return complete_; }

  /// Shortest path from start to goal. Thread-safe (const; no shared scratch state).
  PathResult Query(Vec2 start, Vec2 goal) const;

 private:
  ObstacleMap map_;
  std::vector<int> nodes_;            // convex obstacle vertices
  std::vector<int> adjacency_start_;  // CSR over nodes_
  std::vector<int> adjacency_;        // neighbour node indices
  std::vector<double> weights_;
  bool complete_ = true;
  int rows_done_ = 0;
};

}  // namespace cairn::planning
