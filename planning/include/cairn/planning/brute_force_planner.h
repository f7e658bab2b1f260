#pragma once
// Reference planner for tests and benchmarks: the textbook O(n^3) visibility graph (every pair
// of obstacle vertices, every edge tested, no pruning) searched with Dijkstra.
#include "cairn/planning/visibility_graph.h"

namespace cairn::planning {

class BruteForcePlanner {
 public:
  explicit BruteForcePlanner(const ObstacleMap& map);
  PathResult Query(Vec2 start, Vec2 goal) const;
  int num_edges() const { return num_edges_; }

 private:
  const ObstacleMap& map_;
  std::vector<std::vector<std::pair<int, double>>> adjacency_;
  int num_edges_ = 0;
};

}  // namespace cairn::planning
