#pragma once
// `cairn bench-planners SPEC.json --out DIR` (issue "Planner benchmarks", item 5).
#include <string>

namespace cairn::app {

struct BenchPlannersArgs {
  std::string spec;
  std::string out_dir = "out/bench_planners";
};
int RunBenchPlanners(const BenchPlannersArgs& args);

}  // namespace cairn::app
