#include "cairn/planning/sampling_planner.h"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/informedtrees/AITstar.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <mutex>
#include <sstream>

namespace cairn::planning {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

using Factory = std::function<ob::PlannerPtr(const ob::SpaceInformationPtr&)>;

const std::map<std::string, Factory>& Factories() {
  static const std::map<std::string, Factory> f = {
      {"RRTConnect", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::RRTConnect>(si); }},
      {"RRTstar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::RRTstar>(si); }},
      {"InformedRRTstar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::InformedRRTstar>(si); }},
      {"PRM", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::PRM>(si); }},
      {"PRMstar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::PRMstar>(si); }},
      {"LazyPRMstar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::LazyPRMstar>(si); }},
      {"BITstar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::BITstar>(si); }},
      {"ABITstar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::ABITstar>(si); }},
      {"AITstar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::AITstar>(si); }},
      {"FMT", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::FMT>(si); }},
  };
  return f;
}

Vec2 At(const ob::State* s) {
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  return {v->values[0], v->values[1]};
}

// Exact motion checking: the whole segment against the grown obstacles' edges.
class SegmentValidator : public ob::MotionValidator {
 public:
  SegmentValidator(const ob::SpaceInformationPtr& si, const ObstacleMap& map) : ob::MotionValidator(si), map_(map) {}
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    if (!si_->isValid(b)) {
      ++invalid_;
      return false;
    }
    const bool clear = map_.SegmentClear(At(a), At(b));
    clear ? ++valid_ : ++invalid_;
    return clear;
  }
  // The last valid point, to 1e-6 of the segment by bisection on the exact predicate.
  bool checkMotion(const ob::State* a, const ob::State* b, std::pair<ob::State*, double>& last_valid) const override {
    if (checkMotion(a, b)) return true;
    const Vec2 p = At(a), q = At(b);
    double lo = 0, hi = 1;
    while (hi - lo > 1e-6) {
      const double mid = (lo + hi) / 2;
      const Vec2 m{p.x + mid * (q.x - p.x), p.y + mid * (q.y - p.y)};
      (!map_.Contains(m) && map_.SegmentClear(p, m)) ? lo = mid : hi = mid;
    }
    if (last_valid.first) si_->getStateSpace()->interpolate(a, b, lo, last_valid.first);
    last_valid.second = lo;
    return false;
  }

 private:
  const ObstacleMap& map_;
};

double Length(const std::vector<Vec2>& path) {
  double l = 0;
  for (size_t i = 1; i < path.size(); ++i) l += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
  return l;
}

std::mutex& OmplMutex() {
  static std::mutex m;
  return m;
}

}  // namespace

const std::vector<std::string>& SamplingPlannerNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& [name, f] : Factories()) n.push_back(name);
    return n;
  }();
  return names;
}

std::string SamplingPlannerList() {
  std::string out;
  for (const auto& n : SamplingPlannerNames()) out += (out.empty() ? "" : ", ") + n;
  return out;
}

PathResult PlanWithOmpl(const ObstacleMap& map, Vec2 start, Vec2 goal, const SamplingPlannerOptions& o) {
  PathResult r;
  const auto factory = Factories().find(o.planner);
  if (factory == Factories().end()) {
    r.message = "unknown planner \"" + o.planner + "\"; known: visibility_graph, " + SamplingPlannerList();
    return r;
  }
  if (!(o.time_limit > 0 && o.time_limit <= 3600)) {
    r.message = "time_limit must be in (0, 3600] s, got " + geometry::FullPrecision(o.time_limit);
    return r;
  }
  if (o.seed == 0) {
    r.message = "seed must be positive";
    return r;
  }
  if (auto refused = CheckEndpoints(map, start, goal)) return *refused;
  // Bounds: the obstacles, start and goal, with a margin of a tenth of the extent (at least 1 m)
  // so paths can go round the outermost obstacles.
  double x0 = std::min(start.x, goal.x), x1 = std::max(start.x, goal.x);
  double y0 = std::min(start.y, goal.y), y1 = std::max(start.y, goal.y);
  for (int i = 0; i < map.num_vertices(); ++i) {
    const Vec2 v = map.vertex(i);
    x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
  }
  const double margin = std::max(1.0, 0.1 * std::max(x1 - x0, y1 - y0));

  std::lock_guard<std::mutex> lock(OmplMutex());
  ompl::msg::noOutputHandler();  // OMPL's console chatter is not Cairn's output
  ompl::RNG::setSeed(o.seed);
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, x0 - margin), bounds.setHigh(0, x1 + margin);
  bounds.setLow(1, y0 - margin), bounds.setHigh(1, y1 + margin);
  space->setBounds(bounds);
  og::SimpleSetup ss(space);
  const auto si = ss.getSpaceInformation();
  ss.setStateValidityChecker([&map](const ob::State* s) { return !map.Contains(At(s)); });
  si->setMotionValidator(std::make_shared<SegmentValidator>(si, map));
  ob::ScopedState<> s(space), g(space);
  s[0] = start.x, s[1] = start.y, g[0] = goal.x, g[1] = goal.y;
  ss.setStartAndGoalStates(s, g);
  ss.setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
  ss.setPlanner(factory->second(si));
  const ob::PlannerStatus status = ss.solve(o.time_limit);
  std::vector<Vec2> path;
  if (ss.haveSolutionPath()) {
    if (o.simplify && status == ob::PlannerStatus::EXACT_SOLUTION) ss.simplifySolution();
    for (const auto* st : ss.getSolutionPath().getStates()) path.push_back(At(st));
  }
  if (status == ob::PlannerStatus::EXACT_SOLUTION && !path.empty()) {
    path.front() = start, path.back() = goal;  // exact end points (OMPL copies them anyway)
    r.status = PathStatus::kOk;
    r.path = std::move(path);
    r.length = Length(r.path);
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
