#include "cairn/planning/ompl_setup.h"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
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

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include "cairn/planning/detail/dubins_state_space.h"
#include "cairn/planning/ompl_visibility_graph.h"
#include "cairn/planning/sampling_planner.h"

namespace cairn::planning {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

using Factory = std::function<ob::PlannerPtr(const ob::SpaceInformationPtr&)>;

// OMPL 1.5's tree-based informed planners answer their progress properties (read by
// ompl::tools::Benchmark from another thread while solve() runs) from a nearest-neighbour
// structure that is not thread-safe: `cairn bench-planners` died with SIGSEGV inside
// BITstar::currentVertexProgressProperty in the fourth BIT* run on the runway. Without progress
// properties Benchmark does not poll them; the run's results are unchanged.
template <typename P>
class WithoutProgressPolling : public P {
 public:
  explicit WithoutProgressPolling(const ob::SpaceInformationPtr& si) : P(si) { this->plannerProgressProperties_.clear(); }
};

const std::map<std::string, Factory>& Factories() {
  static const std::map<std::string, Factory> f = {
      {"RRTConnect", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::RRTConnect>(si); }},
      {"RRTstar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::RRTstar>(si); }},
      {"InformedRRTstar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::InformedRRTstar>(si); }},
      {"PRM", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::PRM>(si); }},
      {"PRMstar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::PRMstar>(si); }},
      {"LazyPRMstar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::LazyPRMstar>(si); }},
      {"BITstar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<WithoutProgressPolling<og::BITstar>>(si); }},
      {"ABITstar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<WithoutProgressPolling<og::ABITstar>>(si); }},
      {"AITstar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<WithoutProgressPolling<og::AITstar>>(si); }},
      {"FMT", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::FMT>(si); }},
  };
  return f;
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
    const bool clear = map_.SegmentClear(R2State(a), R2State(b));
    clear ? ++valid_ : ++invalid_;
    return clear;
  }
  // The last valid point, to 1e-6 of the segment by bisection on the exact predicate.
  bool checkMotion(const ob::State* a, const ob::State* b, std::pair<ob::State*, double>& last_valid) const override {
    if (checkMotion(a, b)) return true;
    const Vec2 p = R2State(a), q = R2State(b);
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

Vec2 Se2Position(const ob::State* s) {
  const auto* v = s->as<ob::SE2StateSpace::StateType>();
  return {v->getX(), v->getY()};
}

// A state is valid outside every grown obstacle; its clearance is the distance to the nearest
// one, so OMPL's Benchmark logs real "solution clearance" values (a bare validity function
// reports 0 for every state).
class ObstacleValidityChecker : public ob::StateValidityChecker {
 public:
  ObstacleValidityChecker(const ob::SpaceInformationPtr& si, const ObstacleMap& map, bool se2)
      : ob::StateValidityChecker(si), map_(map), se2_(se2) {
    specs_.clearanceComputationType = ob::StateValidityCheckerSpecs::EXACT;
  }
  bool isValid(const ob::State* s) const override { return !map_.Contains(Position(s)); }
  double clearance(const ob::State* s) const override { return map_.Clearance(Position(s)); }

 private:
  Vec2 Position(const ob::State* s) const { return se2_ ? Se2Position(s) : R2State(s); }
  const ObstacleMap& map_;
  bool se2_;
};

// Step along a curve of radius >= R whose chord stays within `chord` of it: sagitta L²/(8R).
double CurveStep(double turning_radius, double chord) { return std::sqrt(8 * turning_radius * chord); }

// Curved motions (Dubins, Reeds-Shepp): the polyline through points of the curve no farther apart
// than CurveStep, each segment checked exactly. With `both_ways` (set for the roadmap planners,
// WalksEdgesBothWays) in a space whose motions are not reversible (Dubins: the curve from b to a
// is not the one from a to b reversed) a motion is valid only when both curves are clear: PRM,
// PRM* and LazyPRM* keep undirected edges and walk an edge checked as a -> b from b to a; without
// this, bench-planners' independent check found PRM* paths on the runway's Dubins problem that cut
// a crater. Tree planners grow directed edges and keep the one-way check (both ways would refuse
// most motions into a goal with a fixed heading).
class CurveValidator : public ob::MotionValidator {
 public:
  CurveValidator(const ob::SpaceInformationPtr& si, const ObstacleMap& map, double step)
      : ob::MotionValidator(si), map_(map), step_(step) {}
  void set_both_ways(bool both) { both_ways_ = both; }
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    std::pair<ob::State*, double> unused{nullptr, 0};
    return checkMotion(a, b, unused);
  }
  bool checkMotion(const ob::State* a, const ob::State* b, std::pair<ob::State*, double>& last_valid) const override {
    if (!si_->isValid(b)) {
      ++invalid_;
      last_valid.second = 0;
      return false;
    }
    double reached = 1;
    bool clear = CurveClear(a, b, &reached);
    if (clear && both_ways_ && !si_->getStateSpace()->hasSymmetricInterpolate()) {
      double unused = 1;
      clear = CurveClear(b, a, &unused);
      if (!clear) reached = 0;  // the way back is blocked: no part of this edge is usable both ways
    }
    if (!clear) {
      last_valid.second = reached;
      if (last_valid.first) si_->getStateSpace()->interpolate(a, b, reached, last_valid.first);
    }
    clear ? ++valid_ : ++invalid_;
    return clear;
  }

 private:
  bool both_ways_ = false;
  // The curve a -> b, point by point; on a block, *reached is the fraction clear before it.
  bool CurveClear(const ob::State* a, const ob::State* b, double* reached) const {
    const double length = si_->distance(a, b);
    const int n = std::max(1, static_cast<int>(std::ceil(length / step_)));
    ob::State* s = si_->allocState();
    Vec2 previous = Se2Position(a);
    bool clear = true;
    int k = 1;
    for (; k <= n && clear; ++k) {
      si_->getStateSpace()->interpolate(a, b, static_cast<double>(k) / n, s);
      const Vec2 p = Se2Position(s);
      clear = !map_.Contains(p) && map_.SegmentClear(previous, p);
      previous = p;
    }
    if (!clear) *reached = static_cast<double>(k - 2) / n;
    si_->freeState(s);
    return clear;
  }

 private:
  const ObstacleMap& map_;
  double step_;
};

// The plane's bounds: the obstacles, start and goal, with a margin of a tenth of the extent (at
// least 1 m) so paths can go round the outermost obstacles.
ob::RealVectorBounds PlaneBounds(const ObstacleMap& map, Vec2 start, Vec2 goal) {
  double x0 = std::min(start.x, goal.x), x1 = std::max(start.x, goal.x);
  double y0 = std::min(start.y, goal.y), y1 = std::max(start.y, goal.y);
  for (int i = 0; i < map.num_vertices(); ++i) {
    const Vec2 v = map.vertex(i);
    x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
  }
  const double margin = std::max(1.0, 0.1 * std::max(x1 - x0, y1 - y0));
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, x0 - margin), bounds.setHigh(0, x1 + margin);
  bounds.setLow(1, y0 - margin), bounds.setHigh(1, y1 + margin);
  return bounds;
}

}  // namespace

std::string CheckStateSpace(const StateSpaceSpec& spec) {
  if (spec.kind == "R2") return "";
  if (spec.kind != "dubins" && spec.kind != "reeds_shepp")
    return "state_space must be \"R2\", \"dubins\" or \"reeds_shepp\", got \"" + spec.kind + "\"";
  if (!(spec.turning_radius > 0 && spec.turning_radius < 1e6))
    return "turning_radius must be in (0, 1e6) m for " + spec.kind + ", got " + geometry::FullPrecision(spec.turning_radius);
  if (!std::isfinite(spec.start_yaw) || !std::isfinite(spec.goal_yaw)) return "start_yaw and goal_yaw must be finite";
  return "";
}

std::string CheckTurningRadiusForExtent(const StateSpaceSpec& spec, const ObstacleMap& map, Vec2 start, Vec2 goal) {
  if (spec.kind == "R2") return "";
  const ob::RealVectorBounds bounds = PlaneBounds(map, start, goal);
  const double extent = std::hypot(bounds.high[0] - bounds.low[0], bounds.high[1] - bounds.low[1]);
  const double least = kMinTurningRadiusOfExtent * extent;
  if (spec.turning_radius >= least) return "";
  return "turning_radius " + geometry::FullPrecision(spec.turning_radius) + " m is below " +
         geometry::FullPrecision(kMinTurningRadiusOfExtent) + " of the problem's extent (" +
         geometry::FullPrecision(extent) + " m), the least the curve checks can follow: at least " +
         geometry::FullPrecision(least) + " m";
}

Vec2 PlanarPosition(const ob::State* s, const StateSpaceSpec& spec) {
  return spec.kind == "R2" ? R2State(s) : Se2Position(s);
}

std::unique_ptr<og::SimpleSetup> MakeSetup(const ObstacleMap& map, Vec2 start, Vec2 goal, const StateSpaceSpec& spec) {
  if (spec.kind == "R2") return MakeR2Setup(map, start, goal);
  std::shared_ptr<ob::SE2StateSpace> space;
  if (spec.kind == "dubins") space = std::make_shared<detail::DubinsStateSpace>(spec.turning_radius);  // OMPL 1.5.2 asserts
  else space = std::make_shared<ob::ReedsSheppStateSpace>(spec.turning_radius);
  space->setBounds(PlaneBounds(map, start, goal));
  auto ss = std::make_unique<og::SimpleSetup>(space);
  const auto si = ss->getSpaceInformation();
  ss->setStateValidityChecker(std::make_shared<ObstacleValidityChecker>(si, map, true));
  si->setMotionValidator(std::make_shared<CurveValidator>(si, map, CurveStep(spec.turning_radius, kCurveChordTolerance)));
  ob::ScopedState<ob::SE2StateSpace> s(space), g(space);
  s->setXY(start.x, start.y);
  s->setYaw(spec.start_yaw);
  g->setXY(goal.x, goal.y);
  g->setYaw(spec.goal_yaw);
  ss->setStartAndGoalStates(s, g);
  ss->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
  return ss;
}

std::shared_ptr<og::PathGeometric> PathThrough(const ob::SpaceInformationPtr& si, const std::vector<Vec2>& points) {
  auto path = std::make_shared<og::PathGeometric>(si);
  ob::State* s = si->allocState();
  for (const Vec2& p : points) {
    auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    v->values[0] = p.x;
    v->values[1] = p.y;
    path->append(s);  // copies the state
  }
  si->freeState(s);
  return path;
}

std::vector<Vec2> DensePath(const og::PathGeometric& path, const StateSpaceSpec& spec, double chord) {
  std::vector<Vec2> out;
  if (spec.kind == "R2") {
    for (size_t i = 0; i < path.getStateCount(); ++i) out.push_back(R2State(path.getState(i)));
    return out;
  }
  og::PathGeometric dense(path);
  const double step = CurveStep(spec.turning_radius, chord);
  dense.interpolate(std::max<unsigned>(2, static_cast<unsigned>(std::ceil(path.length() / step)) + 1));
  for (size_t i = 0; i < dense.getStateCount(); ++i) out.push_back(Se2Position(dense.getState(i)));
  return out;
}

Vec2 R2State(const ob::State* s) {
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  return {v->values[0], v->values[1]};
}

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

ob::PlannerPtr MakeSamplingPlanner(const std::string& name, const ob::SpaceInformationPtr& si) {
  const auto f = Factories().find(name);
  return f == Factories().end() ? nullptr : f->second(si);
}

ob::PlannerPtr MakePlanner(const std::string& name, const ob::SpaceInformationPtr& si, const ObstacleMap& map) {
  if (name == "visibility_graph") return std::make_shared<OmplVisibilityGraph>(si, map);
  return MakeSamplingPlanner(name, si);
}

bool WalksEdgesBothWays(const std::string& planner) {
  return planner == "PRM" || planner == "PRMstar" || planner == "LazyPRMstar";
}

void CheckMotionsBothWays(const ob::SpaceInformationPtr& si, bool both) {
  if (auto curve = std::dynamic_pointer_cast<CurveValidator>(si->getMotionValidator())) curve->set_both_ways(both);
}

std::unique_ptr<og::SimpleSetup> MakeR2Setup(const ObstacleMap& map, Vec2 start, Vec2 goal) {
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  space->setBounds(PlaneBounds(map, start, goal));
  auto ss = std::make_unique<og::SimpleSetup>(space);
  const auto si = ss->getSpaceInformation();
  ss->setStateValidityChecker(std::make_shared<ObstacleValidityChecker>(si, map, false));
  si->setMotionValidator(std::make_shared<SegmentValidator>(si, map));
  ob::ScopedState<> s(space), g(space);
  s[0] = start.x, s[1] = start.y, g[0] = goal.x, g[1] = goal.y;
  ss->setStartAndGoalStates(s, g);
  ss->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
  return ss;
}

}  // namespace cairn::planning
