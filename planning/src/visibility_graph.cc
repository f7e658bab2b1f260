#include "cairn/planning/visibility_graph.h"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <limits>
#include <queue>
#include <thread>

namespace cairn::planning {
namespace {

using geometry::Distance;

struct OpenEntry {
  double f;
  double g;
  int node;
  bool from_start_unverified;  // lazily checked start edge (LazyPRM-style)
  bool operator>(const OpenEntry& o) const { return f > o.f; }
};

}  // namespace

VisibilityGraph::VisibilityGraph(ObstacleMap map, VisibilityGraphOptions options)
    : map_(std::move(map)) {
  for (int v = 0; v < map_.num_vertices(); ++v) {
    if (map_.IsConvex(v)) nodes_.push_back(v);
  }
  const int n = num_nodes();
  int threads = options.threads > 0 ? options.threads
                                    : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::clamp(threads, 1, std::max(1, n / 64 + 1));

  // Each worker takes rows i = w, w + T, ... and tests pairs (i, j > i); results are merged.
  std::vector<std::vector<std::pair<int, int>>> found(threads);
  const bool has_deadline = options.deadline != std::chrono::steady_clock::time_point::max() || options.cancel;
  auto past = [&] {
    return (options.cancel && options.cancel->load(std::memory_order_relaxed)) ||
           std::chrono::steady_clock::now() > options.deadline;
  };
  std::atomic<bool> late{has_deadline && past()};
  std::atomic<int> rows{0};
  // Every node's point and its two neighbours' points, in node order: the pair loop below streams
  // through them instead of looking up vertex, prev and next for every candidate.
  std::vector<Vec2> at(n), before(n), after(n);
  for (int i = 0; i < n; ++i) {
    at[i] = map_.vertex(nodes_[i]);
    before[i] = map_.vertex(map_.prev(nodes_[i]));
    after[i] = map_.vertex(map_.next(nodes_[i]));
  }
  // ObstacleMap::IsTangent(v, x) on those copies, the same arithmetic: the line through the
  // corner c and x leaves both neighbours on one side.
  auto tangent = [](Vec2 c, Vec2 prev, Vec2 next, Vec2 x) {
    const double s1 = geometry::Orient(x, c, prev), s2 = geometry::Orient(x, c, next);
    return !((int(s1 > 0.0) & int(s2 < 0.0)) | (int(s1 < 0.0) & int(s2 > 0.0)));
  };
  auto work = [&](int w) {
    auto& out = found[w];
    std::vector<uint8_t> candidate;
    for (int i = w; i < n; i += threads) {
      if (has_deadline && (late.load(std::memory_order_relaxed) || past())) {
        late = true;
        return;
      }
      rows.fetch_add(1, std::memory_order_relaxed);
      const int vi = nodes_[i];
      const Vec2 pi = at[i], ai = before[i], bi = after[i];
      // The tangency of every candidate first, as a branch-free pass the compiler vectorises
      // (about one pair in 25 passes both tests), then the segment test at the survivors.
      candidate.resize(n);
      for (int j = i + 1; j < n; ++j)
        candidate[j] = static_cast<uint8_t>(int(!(pi == at[j])) & int(tangent(pi, ai, bi, at[j])) &
                                            int(tangent(at[j], before[j], after[j], pi)));
      for (int j = i + 1; j < n; ++j)
        if (candidate[j] && map_.SegmentClear(pi, at[j], vi, nodes_[j])) out.emplace_back(i, j);
    }
  };
  std::vector<std::thread> pool;
  if (!late) {
    for (int w = 1; w < threads; ++w) pool.emplace_back(work, w);
    work(0);
  }
  for (auto& t : pool) t.join();
  rows_done_ = rows.load();
  if (late) {
    complete_ = false;  // a partial graph could return a longer path as "shortest": keep none
    return;
  }

  std::vector<int> degree(n + 1, 0);
  for (const auto& list : found)
    for (const auto& [i, j] : list) {
      ++degree[i + 1];
      ++degree[j + 1];
    }
  for (int k = 0; k < n; ++k) degree[k + 1] += degree[k];
  adjacency_start_ = degree;
  adjacency_.assign(degree.back(), -1);
  weights_.assign(degree.back(), 0.0);
  std::vector<int> fill(degree.begin(), degree.end() - 1);
  for (const auto& list : found)
    for (const auto& [i, j] : list) {
      const double w = Distance(map_.vertex(nodes_[i]), map_.vertex(nodes_[j]));
      adjacency_[fill[i]] = j;
      weights_[fill[i]++] = w;
      adjacency_[fill[j]] = i;
      weights_[fill[j]++] = w;
    }
}

std::vector<std::pair<int, int>> VisibilityGraph::Edges() const {
  std::vector<std::pair<int, int>> edges;
  for (int i = 0; i < num_nodes(); ++i)
    for (int k = adjacency_start_[i]; k < adjacency_start_[i + 1]; ++k)
      if (adjacency_[k] > i) edges.emplace_back(nodes_[i], nodes_[adjacency_[k]]);
  return edges;
}

std::optional<PathResult> CheckEndpoints(const ObstacleMap& map, Vec2 start, Vec2 goal) {
  PathResult result;
  if (!geometry::IsFinite(start) || !geometry::IsFinite(goal)) {
    result.status = PathStatus::kInvalidRequest;
    result.message = "start and goal must be finite: start " + geometry::FullPrecision(start) +
                     ", goal " + geometry::FullPrecision(goal);
    return result;
  }
  if (map.Contains(start)) {
    result.status = PathStatus::kStartInCollision;
    result.message = "start " + geometry::FullPrecision(start) + " lies inside a grown obstacle";
    return result;
  }
  if (map.Contains(goal)) {
    result.status = PathStatus::kGoalInCollision;
    result.message = "goal " + geometry::FullPrecision(goal) + " lies inside a grown obstacle";
    return result;
  }
  return std::nullopt;
}

PathResult VisibilityGraph::Query(Vec2 start, Vec2 goal) const {
  PathResult result;
  if (!complete_) {
    result.status = PathStatus::kTimeout;
    result.message =
        num_nodes() == 0 && rows_done_ == 0
            ? std::string("the craters were not grown (CGAL Minkowski sums) before the deadline")
            : "the visibility graph of " + std::to_string(num_nodes()) +
                  " convex grown-obstacle vertices was not built before the deadline (" +
                  std::to_string(rows_done_) + " of " + std::to_string(num_nodes()) + " rows)";
    result.message += "; give a larger deadline_ms, or fewer or coarser craters";
    return result;
  }
  if (auto refused = CheckEndpoints(map_, start, goal)) return *refused;
  if (map_.SegmentClear(start, goal)) {
    result.status = PathStatus::kOk;
    result.message = "goal directly visible from start";
    result.path = {start, goal};
    result.length = Distance(start, goal);
    return result;
  }

  const int n = num_nodes();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr int kFromStart = -1;
  std::vector<double> g(n, kInf);
  std::vector<int> parent(n, kFromStart);
  std::vector<char> closed(n, 0);
  std::priority_queue<OpenEntry, std::vector<OpenEntry>, std::greater<OpenEntry>> open;
  auto h = [&](int k) { return Distance(map_.vertex(nodes_[k]), goal); };

  // Start edges are evaluated lazily: pushed with their optimistic cost and checked for
  // visibility only when popped. Most are never popped, so a query costs far less than n rays.
  for (int k = 0; k < n; ++k) {
    const Vec2 p = map_.vertex(nodes_[k]);
    if (p == start || !map_.IsTangent(nodes_[k], start)) continue;
    const double d = Distance(start, p);
    open.push({d + h(k), d, k, true});
  }
  while (!open.empty()) {
    const OpenEntry top = open.top();
    open.pop();
    const int k = top.node;
    if (closed[k] || top.g > g[k]) continue;
    const int vk = nodes_[k];
    const Vec2 pk = map_.vertex(vk);
    if (top.from_start_unverified) {
      if (!map_.SegmentClear(start, pk, -1, vk)) continue;
      g[k] = top.g;
      parent[k] = kFromStart;
    }
    closed[k] = 1;
    ++result.expanded_nodes;
    // The paper's stopping rule: the goal is reachable from here by a straight segment.
    if (map_.IsTangent(vk, goal) && map_.SegmentClear(pk, goal, vk, -1)) {
      std::vector<Vec2> reversed = {goal};
      for (int c = k; c != kFromStart; c = parent[c]) reversed.push_back(map_.vertex(nodes_[c]));
      reversed.push_back(start);
      result.path.assign(reversed.rbegin(), reversed.rend());
      result.length = g[k] + Distance(pk, goal);
      result.status = PathStatus::kOk;
      result.message = "shortest path found";
      return result;
    }
    for (int e = adjacency_start_[k]; e < adjacency_start_[k + 1]; ++e) {
      const int m = adjacency_[e];
      if (closed[m]) continue;
      // A path that turns at k must wrap around k's obstacle: both edges tangent at k.
      const double ng = g[k] + weights_[e];
      if (ng < g[m]) {
        g[m] = ng;
        parent[m] = k;
        open.push({ng + h(m), ng, m, false});
      }
    }
  }
  result.status = PathStatus::kNoPath;
  result.message = "goal " + geometry::FullPrecision(goal) + " is not reachable from start " +
                   geometry::FullPrecision(start) + ": they are separated by grown obstacles";
  return result;
}

}  // namespace cairn::planning
