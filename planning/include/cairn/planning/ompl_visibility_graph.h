#pragma once
// Cairn's exact planner inside OMPL (issue "Planner benchmarks", item 2): the reduced visibility
// graph of Crane & Nease 2A/1 as an ompl::base::Planner, so OMPL's own ompl::tools::Benchmark runs
// it beside RRT*, BIT* and friends (it is logged as "geometric_VisibilityGraph") and code written
// against OMPL can call it. Opt-in: the one Cairn header that includes OMPL, so whoever includes
// it needs OMPL's include directory (libompl-dev: /usr/include/ompl-1.5).
#include <memory>
#include <vector>

#include <ompl/base/Planner.h>

#include "cairn/planning/obstacle_map.h"
#include "cairn/planning/visibility_graph.h"

namespace cairn::planning {

/// For a 2-D RealVectorStateSpace (x, y [m]) and a single goal state (ompl::base::GoalState).
/// The obstacles are `map`'s grown polygons, not the space information's validity checker: the
/// answer comes from the exact geometry, and is valid under any checker that agrees with the map
/// (PlanWithOmpl's does). Each solve() after clear() builds the graph again (build + query is the
/// exact planner's cost for a new world, as a sampling planner's roadmap is its), so every run of
/// a benchmark pays it; further solves without clear() only query. Statuses: EXACT_SOLUTION;
/// INVALID_START / INVALID_GOAL inside an obstacle; ABORT when no path exists (proved, not a
/// timeout) or the space is not 2-D; TIMEOUT when `ptc` fired during the build.
class OmplVisibilityGraph : public ompl::base::Planner {
 public:
  OmplVisibilityGraph(const ompl::base::SpaceInformationPtr& si, ObstacleMap map, VisibilityGraphOptions options = {});
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  void clear() override;
  void getPlannerData(ompl::base::PlannerData& data) const override;
  /// The last solve's outcome as Cairn says it (status and message, e.g. "no path").
  const PathResult& last_result() const { return last_; }

 private:
  ObstacleMap map_;
  VisibilityGraphOptions options_;
  std::unique_ptr<VisibilityGraph> graph_;
  PathResult last_;
};

}  // namespace cairn::planning
