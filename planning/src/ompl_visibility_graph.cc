#include "cairn/planning/ompl_visibility_graph.h"

#include "cairn/planning/ompl_setup.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <atomic>
#include <chrono>
#include <thread>

namespace cairn::planning {

namespace ob = ompl::base;

OmplVisibilityGraph::OmplVisibilityGraph(const ob::SpaceInformationPtr& si, ObstacleMap map,
                                         VisibilityGraphOptions options)
    : ob::Planner(si, "VisibilityGraph"), map_(std::move(map)), options_(options) {
  specs_.approximateSolutions = false;
  specs_.optimizingPaths = true;  // the path is the shortest among the grown obstacles (2A/1)
  specs_.multithreaded = options_.threads != 1;
}

void OmplVisibilityGraph::clear() {
  ob::Planner::clear();
  graph_.reset();
  last_ = {};
}

ob::PlannerStatus OmplVisibilityGraph::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  if (si_->getStateDimension() != 2 || !dynamic_cast<const ob::RealVectorStateSpace*>(si_->getStateSpace().get())) {
    OMPL_ERROR("%s: needs a 2-D RealVectorStateSpace", getName().c_str());
    return ob::PlannerStatus::ABORT;
  }
  const ob::State* start = pis_.nextStart();
  if (!start) return ob::PlannerStatus::INVALID_START;
  const auto* goal = dynamic_cast<const ob::GoalState*>(pdef_->getGoal().get());
  if (!goal) return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  if (!graph_) {
    // The termination condition stops the (quadratic) build the way cairnd's shutdown does.
    std::atomic<bool> stop{false}, built{false};
    VisibilityGraphOptions options = options_;
    options.cancel = &stop;
    std::thread watch([&] {
      while (!built && !ptc) std::this_thread::sleep_for(std::chrono::milliseconds(5));
      if (!built) stop = true;
    });
    graph_ = std::make_unique<VisibilityGraph>(map_, options);
    built = true;
    watch.join();
  }
  last_ = graph_->Query(R2State(start), R2State(goal->getState()));
  switch (last_.status) {
    case QueryStatus::kOk: {
      pdef_->addSolutionPath(PathThrough(si_, last_.path), false, 0.0, getName());
      return ob::PlannerStatus::EXACT_SOLUTION;
    }
    case QueryStatus::kStartInCollision: return ob::PlannerStatus::INVALID_START;
    case QueryStatus::kGoalInCollision: return ob::PlannerStatus::INVALID_GOAL;
    case QueryStatus::kTimeout: return ob::PlannerStatus::TIMEOUT;
    default: return ob::PlannerStatus::ABORT;  // no path (proved), or a refused query
  }
}

void OmplVisibilityGraph::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  if (last_.path.size() < 2) return;
  // PlannerData keeps state pointers: one state per vertex, then a deep copy owned by `data`.
  std::vector<ob::State*> states;
  for (const Vec2& p : last_.path) {
    ob::State* s = si_->allocState();
    auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    v->values[0] = p.x;
    v->values[1] = p.y;
    states.push_back(s);
  }
  data.addStartVertex(ob::PlannerDataVertex(states.front()));
  data.addGoalVertex(ob::PlannerDataVertex(states.back()));
  for (size_t i = 1; i < states.size(); ++i)
    data.addEdge(ob::PlannerDataVertex(states[i - 1]), ob::PlannerDataVertex(states[i]));
  data.decoupleFromPlanner();
  for (ob::State* s : states) si_->freeState(s);
}

}  // namespace cairn::planning
