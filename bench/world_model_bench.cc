// Map insertion throughput on OctoMap's scan.dat (88k points, sensor at the origin), at 10 and
// 5 cm, Cairn's insertion next to OctoMap's plain insertPointCloud of the same cloud in the same
// run (issue target: >= 3x on this 2-core machine, same occupancy: tests check it voxel for voxel).
#include <benchmark/benchmark.h>

#include <memory>

#include "cairn/perception/point_cloud_io.h"
#include "cairn/perception/world_model.h"

namespace {

using namespace cairn::perception;

const std::vector<Eigen::Vector3d>& Scan() {
  static const std::vector<Eigen::Vector3d> pts = [] {
    std::string error;
    auto p = ReadPointCloud("/work/shared/data/octomap/scan.dat.bz2", &error);
    if (!p) std::fprintf(stderr, "%s\n", error.c_str());
    return p.value_or(std::vector<Eigen::Vector3d>{});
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
    w->InsertPointCloud(Scan(), Eigen::Vector3d::Zero(), -1, fast);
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

BENCHMARK(BM_Insert_Cairn)->Arg(10)->Arg(5)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Insert_OctomapInsertPointCloud)->Arg(10)->Arg(5)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
