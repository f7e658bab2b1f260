#include "cairn/planning/sampling_planner.h"

#include "cairn/planning/ompl_seeding.h"
#include "cairn/planning/ompl_setup.h"
#include "cairn/planning/path_planners.h"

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
  PathProblem problem;
  problem.obstacles = &map;
  problem.start = start, problem.goal = goal;
  problem.space = space;
  problem.seed = o.seed;
  problem.simplify = o.simplify;
  return PathPlanners().Find(o.planner)->Solve(problem, PlanBudget{o.time_limit});
}

namespace detail {
namespace {

// One of OMPL's geometric planners on the grown obstacles (MakeSetup's space, exact validity).
class OmplPathPlanner final : public PathPlanner {
 public:
  explicit OmplPathPlanner(std::string name) : name_(std::move(name)) {}
  const std::string& name() const override { return name_; }
  bool spends_budget() const override { return true; }
  bool needs_graph() const override { return false; }
  bool plans_in(std::string_view) const override { return true; }  // every space MakeSetup makes
  PathResult Solve(const PathProblem& problem, const PlanBudget& budget) const override;

 private:
  std::string name_;
};

PathResult OmplPathPlanner::Solve(const PathProblem& problem, const PlanBudget& budget) const {
  const ObstacleMap& map = *problem.obstacles;
  const Vec2 start = problem.start, goal = problem.goal;
  const StateSpaceSpec& space = problem.space;
  PathResult r;
  // What only this problem's extent can tell (validation knew no map): a curve check steps
  // sqrt(8 R chord), so a tiny turning radius would hold OMPL for ever.
  if (const std::string bad = CheckTurningRadiusForExtent(space, map, start, goal); !bad.empty()) {
    r.message = bad;
    return r;
  }
  if (auto refused = CheckEndpoints(map, start, goal)) return *refused;
  const double time_limit = budget.Seconds();
  const auto clock_start = std::chrono::steady_clock::now();
  const auto seeding = OmplSeeding::Make(problem.seed);
  const auto setup = seeding->Construct([&] { return MakeSetup(map, start, goal, space); });
  og::SimpleSetup& ss = *setup;
  seeding->Install(ss);
  seeding->Construct([&] {
    ss.setPlanner(MakePlanner(name_, ss.getSpaceInformation(), map));
    CheckMotionsBothWays(ss.getSpaceInformation(), WalksEdgesBothWays(name_));
    ss.setup();  // the planner's and simplifier's RNGs, nearest-neighbour structures
  });
  const ob::PlannerStatus status = ss.solve(time_limit);
  std::vector<Vec2> path;
  if (ss.haveSolutionPath()) {
    if (problem.simplify && status == ob::PlannerStatus::EXACT_SOLUTION) ss.simplifySolution();
    path = DensePath(ss.getSolutionPath(), space);
  }
  r.planning_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  if (status == ob::PlannerStatus::EXACT_SOLUTION && !path.empty()) {
    path.front() = start, path.back() = goal;  // exact end points (OMPL copies them anyway)
    r.status = QueryStatus::kOk;
    r.path = std::move(path);
    r.length = space.kind == "R2" ? Length(r.path) : ss.getSolutionPath().length();  // the curve's own length
    r.message = name_ + " found a path" + (problem.simplify ? " (simplified)" : "");
    return r;
  }
  r.status = QueryStatus::kTimeout;
  std::ostringstream limit;
  limit << time_limit;  // as the user wrote it, not to 17 digits
  r.message = name_ + " found no exact solution within " + limit.str() + " s (" + status.asString() + ")" +
              (path.empty() ? "" : "; best approximate path " + geometry::FullPrecision(Length(path)) + " m");
  return r;
}

}  // namespace

std::unique_ptr<PathPlanner> MakeOmplPathPlanner(const std::string& name) { return std::make_unique<OmplPathPlanner>(name); }

}  // namespace detail

}  // namespace cairn::planning
