#pragma once
// The spec of `cairn bench-planners` (docs/examples/bench_planners.json), read strictly: unknown
// keys are errors naming the nearest known one, types and ranges are checked, and the counts of
// problems and planners are bounded before anything is made from them. Apart from the benchmark
// itself (OMPL's Benchmark, DDS) so that the fuzz harness of the spec (tests/fuzz) links only this.
#include <filesystem>
#include <string>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/geometry/polygon.h"
#include "cairn/planning/sampling_planner.h"
#include "cairn/services/arm_messages.h"

namespace cairn::app {

struct Problem {
  std::string name;
  std::vector<geometry::Ring> craters;
  geometry::Vec2 start, goal;
  double robot_radius = 2.45;
  planning::StateSpaceSpec space;  // R2, or a car's dubins / reeds_shepp
  /// "kind": "arm": a joint-space problem, its fields read as an arm_plan request (chain, q_start,
  /// q_goal, clearance, spheres, craters, map relative to the spec).
  bool arm = false;
  services::ArmPlanRequestMsg arm_request;
};

struct ServicePlannerSpec {  // {"service": "cairn/path", "domain": 43, "name": "my_planner"}
  std::string name = "service";
  int domain = 42;
};

struct BenchSpec {
  std::vector<Problem> problems;
  std::vector<std::string> planners;  // names; "service:K" for service_planners[K]
  std::vector<ServicePlannerSpec> service_planners;
  int runs = 10;
  double time_limit = 1.0;   // [s] per run
  double memory_mb = 2048;
  unsigned seed = 1;
};

/// Most planners and problems one spec may name (10^6 planner names took 3.7 GB).
inline constexpr size_t kMaxBenchPlanners = 64, kMaxBenchProblems = 256;

/// The spec in `text`; files it names ("runway", an arm problem's "map") are relative to
/// `spec_dir`. The reason when it cannot be used.
Result<BenchSpec> ParseBenchSpec(const std::string& text, const std::filesystem::path& spec_dir);

}  // namespace cairn::app
