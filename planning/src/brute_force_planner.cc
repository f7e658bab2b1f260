#include "cairn/planning/brute_force_planner.h"

#include <limits>
#include <queue>

namespace cairn::planning {

BruteForcePlanner::BruteForcePlanner(const ObstacleMap& map) : map_(map) {
  const int n = map_.num_vertices();
  adjacency_.resize(n);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const Vec2 a = map_.vertex(i), b = map_.vertex(j);
      if (a == b || !map_.SegmentClearBruteForce(a, b, i, j)) continue;
      const double w = geometry::Distance(a, b);
      adjacency_[i].emplace_back(j, w);
      adjacency_[j].emplace_back(i, w);
      ++num_edges_;
    }
  }
}

PathResult BruteForcePlanner::Query(Vec2 start, Vec2 goal) const {
  PathResult result;
  if (map_.Contains(start)) {
    result.status = QueryStatus::kStartInCollision;
    return result;
  }
  if (map_.Contains(goal)) {
    result.status = QueryStatus::kGoalInCollision;
    return result;
  }
  // Nodes: obstacle vertices 0..n-1, start n, goal n+1; Dijkstra.
  const int n = map_.num_vertices();
  const int s = n, t = n + 1;
  auto neighbours = [&](int u, auto&& fn) {
    const Vec2 pu = u == s ? start : (u == t ? goal : map_.vertex(u));
    const int uv = u < n ? u : -1;
    if (u < n)
      for (const auto& [v, w] : adjacency_[u]) fn(v, w);
    for (int v = 0; v < n; ++v) {
      if (u >= n && map_.SegmentClearBruteForce(pu, map_.vertex(v), uv, v))
        fn(v, geometry::Distance(pu, map_.vertex(v)));
    }
    for (int v : {s, t}) {
      if (v == u) continue;
      const Vec2 pv = v == s ? start : goal;
      if (map_.SegmentClearBruteForce(pu, pv, uv, -1)) fn(v, geometry::Distance(pu, pv));
    }
  };
  std::vector<double> dist(n + 2, std::numeric_limits<double>::infinity());
  std::vector<int> parent(n + 2, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  dist[s] = 0.0;
  open.push({0.0, s});
  while (!open.empty()) {
    const double d = open.top().first;  // not a structured binding: the lambda below captures u
    const int u = open.top().second;
    open.pop();
    if (d > dist[u]) continue;
    if (u == t) break;
    neighbours(u, [&](int v, double w) {
      if (dist[u] + w < dist[v]) {
        dist[v] = dist[u] + w;
        parent[v] = u;
        open.push({dist[v], v});
      }
    });
  }
  if (!(dist[t] < std::numeric_limits<double>::infinity())) {
    result.status = QueryStatus::kNoPath;
    return result;
  }
  std::vector<Vec2> reversed;
  for (int u = t; u != -1; u = parent[u])
    reversed.push_back(u == s ? start : (u == t ? goal : map_.vertex(u)));
  result.path.assign(reversed.rbegin(), reversed.rend());
  result.length = dist[t];
  result.status = QueryStatus::kOk;
  return result;
}

}  // namespace cairn::planning
