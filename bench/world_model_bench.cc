// Map insertion throughput on OctoMap's scan.dat (88k points, sensor at the origin), at 10 and
// 5 cm, Cairn's insertion next to OctoMap's plain insertPointCloud of the same cloud in the same
// run (issue target: >= 3x on this 2-core machine, same occupancy: tests check it voxel for voxel).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <memory>

#include "cairn/perception/point_cloud_io.h"
#include "cairn/perception/world_model.h"

namespace {

using namespace cairn::perception;

const std::vector<Eigen::Vector3d>& Scan() {
  static const std::vector<Eigen::Vector3d> pts = [] {
    auto p = ReadPointCloud(std::string(CAIRN_SOURCE_DIR) + "/data/external/octomap/scan.dat.bz2");
    if (!p) std::fprintf(stderr, "%s\n", p.message().c_str());
    return p ? std::move(*p) : std::vector<Eigen::Vector3d>{};
  }();
  return pts;
}

void Insert(benchmark::State& state, bool fast) {
  const double res = state.range(0) / 100.0;
  MapStats stats;
  for (auto _ : state) {
    // Only the insertion is timed: building and freeing the tree are outside the clock.
    state.PauseTiming();
    auto w = std::make_unique<WorldModel>(res);
    state.ResumeTiming();
    static_cast<void>(w->InsertPointCloud(Scan(), Eigen::Vector3d::Zero(), -1, fast));
    state.PauseTiming();
    stats = w->Stats();
    w.reset();
    state.ResumeTiming();
  }
  state.counters["points_per_s"] = benchmark::Counter(static_cast<double>(Scan().size()) * state.iterations(),
                                                      benchmark::Counter::kIsRate);
  state.counters["nodes"] = static_cast<double>(stats.nodes);
  state.counters["bytes_per_node"] = static_cast<double>(stats.memory_bytes) / std::max<size_t>(1, stats.nodes);
}
void BM_Insert_Cairn(benchmark::State& s) { Insert(s, true); }
void BM_Insert_OctomapInsertPointCloud(benchmark::State& s) { Insert(s, false); }

// Five repetitions of one insertion each, Cairn and OctoMap alternating per resolution; the
// first repetition of a process pays the kernel's page faults for the tree's memory, later ones
// reuse freed memory as a long-running cairnd does. Reported: mean, median, min (the README
// quotes medians and the first, cold, repetition).
void Configure(benchmark::internal::Benchmark* b, int cm) {
  b->Arg(cm)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(5)->ReportAggregatesOnly(false);
  b->ComputeStatistics("min", [](const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); });
}
BENCHMARK(BM_Insert_Cairn)->Apply([](benchmark::internal::Benchmark* b) { Configure(b, 10); });
BENCHMARK(BM_Insert_OctomapInsertPointCloud)->Apply([](benchmark::internal::Benchmark* b) { Configure(b, 10); });
BENCHMARK(BM_Insert_Cairn)->Apply([](benchmark::internal::Benchmark* b) { Configure(b, 5); });
BENCHMARK(BM_Insert_OctomapInsertPointCloud)->Apply([](benchmark::internal::Benchmark* b) { Configure(b, 5); });

}  // namespace

BENCHMARK_MAIN();
