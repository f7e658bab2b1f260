#pragma once
// The crater-path planners behind planner.h's interface: "visibility_graph" (the exact planner of
// 2A/1: A* on the reduced visibility graph, needing the graph built once per crater set) and
// OMPL's sampling planners by their OMPL names (on the grown obstacles alone, in R² or a car's
// SE(2)). A query names one; the registry, not the caller, knows what each needs and plans in.
#include <string_view>

#include "cairn/planning/planner.h"
#include "cairn/planning/sampling_planner.h"
#include "cairn/planning/visibility_graph.h"

namespace cairn::planning {

/// start -> goal among grown obstacles.
struct PathProblem {
  using Solution = PathResult;
  const ObstacleMap* obstacles = nullptr;  // the grown obstacles; always set
  const VisibilityGraph* graph = nullptr;  // their complete visibility graph, for planners that need_graph()
  Vec2 start, goal;
  StateSpaceSpec space;   // "R2" unless the planner plans_in another (CheckStateSpace passed)
  unsigned seed = 1;      // a sampling planner's RNG seed (> 0)
  bool simplify = false;  // OMPL's PathSimplifier on an exact solution
};

class PathPlanner : public Planner<PathProblem> {
 public:
  /// Whether Solve reads problem.graph (built and cached by the caller) or only problem.obstacles.
  virtual bool needs_graph() const = 0;
  /// Whether it plans in `state_space` ("R2", "dubins", "reeds_shepp"; CheckStateSpace says which
  /// spaces exist).
  virtual bool plans_in(std::string_view state_space) const = 0;
};

/// "visibility_graph", then SamplingPlannerNames().
const PlannerRegistry<PathPlanner>& PathPlanners();

namespace detail {
// The implementations PathPlanners() holds (path_planner.cc, sampling_planner.cc).
std::unique_ptr<PathPlanner> MakeVisibilityGraphPlanner();
std::unique_ptr<PathPlanner> MakeOmplPathPlanner(const std::string& name);  // one of SamplingPlannerNames()
}  // namespace detail

}  // namespace cairn::planning
