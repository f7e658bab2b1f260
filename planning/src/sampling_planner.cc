#include "cairn/planning/sampling_planner.h"

#include "cairn/planning/ompl_seeding.h"
#include "cairn/planning/ompl_setup.h"

#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <sstream>

namespace cairn::planning {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

double Length(const std::vector<Vec2>& path) {
  double l = 0;
  for (size_t i = 1; i < path.size(); ++i) l += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
  return l;
}

}  // namespace

Status CheckSamplingRequest(const std::string& planner, double time_limit, unsigned seed, const std::string& also_known) {
  const auto& names = SamplingPlannerNames();
  if (std::find(names.begin(), names.end(), planner) == names.end())
    return Error{"unknown planner \"" + planner + "\"; known: " + also_known + SamplingPlannerList()};
  if (!(time_limit > 0 && time_limit <= 3600))
    return Error{"time_limit must be in (0, 3600] s, got " + geometry::FullPrecision(time_limit)};
  if (seed == 0) return Error{"seed must be positive"};
  return Status();
}

PathResult PlanWithOmpl(const ObstacleMap& map, Vec2 start, Vec2 goal, const SamplingPlannerOptions& o) {
  PathResult r;
  if (Status bad = CheckSamplingRequest(o.planner, o.time_limit, o.seed, "visibility_graph, "); !bad.ok()) {
    r.message = bad.message();
    return r;
  }
  const StateSpaceSpec space{o.state_space, o.turning_radius, o.start_yaw, o.goal_yaw};
  if (const std::string bad = CheckStateSpace(space); !bad.empty()) {
    r.message = bad;
    return r;
  }
  if (const std::string bad = CheckTurningRadiusForExtent(space, map, start, goal); !bad.empty()) {
    r.message = bad;
    return r;
  }
  if (auto refused = CheckEndpoints(map, start, goal)) return *refused;
  const auto seeding = OmplSeeding::Make(o.seed);
  const auto setup = seeding->Construct([&] { return MakeSetup(map, start, goal, space); });
  og::SimpleSetup& ss = *setup;
  seeding->Install(ss);
  seeding->Construct([&] {
    ss.setPlanner(MakePlanner(o.planner, ss.getSpaceInformation(), map));
    CheckMotionsBothWays(ss.getSpaceInformation(), WalksEdgesBothWays(o.planner));
    ss.setup();  // the planner's and simplifier's RNGs, nearest-neighbour structures
  });
  const ob::PlannerStatus status = ss.solve(o.time_limit);
  std::vector<Vec2> path;
  if (ss.haveSolutionPath()) {
    if (o.simplify && status == ob::PlannerStatus::EXACT_SOLUTION) ss.simplifySolution();
    path = DensePath(ss.getSolutionPath(), space);
  }
  if (status == ob::PlannerStatus::EXACT_SOLUTION && !path.empty()) {
    path.front() = start, path.back() = goal;  // exact end points (OMPL copies them anyway)
    r.status = PathStatus::kOk;
    r.path = std::move(path);
    r.length = space.kind == "R2" ? Length(r.path) : ss.getSolutionPath().length();  // the curve's own length
    r.message = o.planner + " found a path" + (o.simplify ? " (simplified)" : "");
    return r;
  }
  r.status = PathStatus::kTimeout;
  std::ostringstream limit;
  limit << o.time_limit;  // as the user wrote it, not to 17 digits
  r.message = o.planner + " found no exact solution within " + limit.str() + " s (" +
              status.asString() + ")" +
              (path.empty() ? "" : "; best approximate path " + geometry::FullPrecision(Length(path)) + " m");
  return r;
}

}  // namespace cairn::planning
