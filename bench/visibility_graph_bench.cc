// Visibility-graph build and query (Crane & Nease 2A/1) against the textbook O(n^3) builder +
// Dijkstra, side by side in one run, on seeded fields of ~100, 1,000 and 10,000 obstacle
// vertices at constant obstacle density. Targets (issue 2, 2-core machine): 1,000 vertices built
// in <= 50 ms and queried in <= 0.5 ms (median); 10,000 built in <= 3 s.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <random>

#include "cairn/geometry/obstacle_growth.h"
#include "cairn/planning/brute_force_planner.h"
#include "cairn/planning/visibility_graph.h"
#include "common/random_field.h"

namespace cairn::planning {
namespace {

// Disjoint-ish 10-gons (union taken) so the vertex count is ~n; density constant in n.
const std::vector<geometry::PolygonWithHoles>& Field(int vertices) {
  static std::map<int, std::vector<geometry::PolygonWithHoles>> cache;
  auto it = cache.find(vertices);
  if (it != cache.end()) return it->second;
  const int polygons = std::max(1, vertices / 10);
  const double size = 12.0 * std::sqrt(static_cast<double>(polygons));
  auto craters = testing::RandomCraterField(1000 + vertices, polygons, size, 1.0, 3.0, 10, 10);
  return cache[vertices] = geometry::UnionPolygons(craters);
}

struct Queries {
  std::vector<std::pair<Vec2, Vec2>> pairs;
};

Queries MakeQueries(const ObstacleMap& map, int vertices, int count) {
  const double size = 12.0 * std::sqrt(std::max(1.0, vertices / 10.0));
  std::mt19937 rng(vertices);
  std::uniform_real_distribution<double> u(0, size);
  Queries q;
  while (static_cast<int>(q.pairs.size()) < count) {
    Vec2 a{u(rng), u(rng)}, b{u(rng), u(rng)};
    if (!map.Contains(a) && !map.Contains(b)) q.pairs.emplace_back(a, b);
  }
  return q;
}

void BM_GraphBuild(benchmark::State& state) {
  const auto& field = Field(static_cast<int>(state.range(0)));
  int edges = 0, n = 0;
  for (auto _ : state) {
    VisibilityGraph graph{ObstacleMap(field)};
    edges = graph.num_edges();
    n = graph.map().num_vertices();
    benchmark::DoNotOptimize(edges);
  }
  state.counters["vertices"] = n;
  state.counters["edges"] = edges;
}

void BM_BruteForceBuild(benchmark::State& state) {
  const ObstacleMap map(Field(static_cast<int>(state.range(0))));
  int edges = 0;
  for (auto _ : state) {
    BruteForcePlanner brute(map);
    edges = brute.num_edges();
    benchmark::DoNotOptimize(edges);
  }
  state.counters["vertices"] = map.num_vertices();
  state.counters["edges"] = edges;
}

void BM_GraphQuery(benchmark::State& state) {
  const int v = static_cast<int>(state.range(0));
  static std::map<int, std::unique_ptr<VisibilityGraph>> graphs;
  auto& graph = graphs[v];
  if (!graph) graph = std::make_unique<VisibilityGraph>(ObstacleMap(Field(v)));
  const Queries q = MakeQueries(graph->map(), v, 64);
  size_t i = 0;
  int ok = 0;
  std::vector<double> us;
  for (auto _ : state) {
    const auto& [a, b] = q.pairs[i++ % q.pairs.size()];
    const auto t0 = std::chrono::steady_clock::now();
    const PathResult r = graph->Query(a, b);
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    ok += r.status == QueryStatus::kOk;
    benchmark::DoNotOptimize(r.length);
  }
  std::sort(us.begin(), us.end());
  state.counters["p50_us"] = us[us.size() / 2];
  state.counters["p99_us"] = us[us.size() * 99 / 100];
  state.counters["vertices"] = graph->map().num_vertices();
  state.counters["ok_fraction"] = static_cast<double>(ok) / std::max<size_t>(1, i);
}

void BM_BruteForceQuery(benchmark::State& state) {
  const int v = static_cast<int>(state.range(0));
  static std::map<int, std::pair<std::unique_ptr<ObstacleMap>, std::unique_ptr<BruteForcePlanner>>> cache;
  auto& entry = cache[v];
  if (!entry.first) {
    entry.first = std::make_unique<ObstacleMap>(Field(v));
    entry.second = std::make_unique<BruteForcePlanner>(*entry.first);
  }
  const Queries q = MakeQueries(*entry.first, v, 64);
  size_t i = 0;
  for (auto _ : state) {
    const auto& [a, b] = q.pairs[i++ % q.pairs.size()];
    const PathResult r = entry.second->Query(a, b);
    benchmark::DoNotOptimize(r.length);
  }
  state.counters["vertices"] = entry.first->num_vertices();
}

BENCHMARK(BM_GraphBuild)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond)
    ->UseRealTime()->Repetitions(3)->ReportAggregatesOnly(true);
BENCHMARK(BM_BruteForceBuild)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond)->UseRealTime()
    ->Iterations(1);
BENCHMARK(BM_GraphQuery)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_BruteForceQuery)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond)
    ->Repetitions(3)->ReportAggregatesOnly(true);

}  // namespace
}  // namespace cairn::planning

BENCHMARK_MAIN();
