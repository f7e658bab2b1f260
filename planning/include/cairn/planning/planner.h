#pragma once
// Planners behind one interface, OMPL's shape (ompl::base::Planner::solve): a problem in, a status
// and a solution out, within a time budget. Implementations are chosen by name from a registry —
// the crater-path planners (the visibility graph of 2A/1 and OMPL's sampling planners) in
// path_planners.h, the arm's OMPL planners in arm_motion_planner.h — so no caller compares planner
// names. Solve trusts its problem: the caller has validated it (a query's Validate, or the
// checking one-shot entry points PlanPath / PlanWithOmpl / PlanArmMotion); what only planning can
// find out (an end in collision, no path, the budget spent) is the solution's status.
#include <algorithm>
#include <chrono>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "cairn/common/query_status.h"
#include "cairn/common/result.h"

namespace cairn::planning {

/// How long a planner may take: its own time limit and an absolute deadline (a request's, which
/// counts time spent queued); whichever comes first. A planner that builds nothing time-bounded
/// (the visibility graph's query) ignores it.
struct PlanBudget {
  double time_limit = 1.0;  // [s]
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();

  /// The seconds left now: the time limit, cut to the deadline, at least 1 ms (so a planner asked
  /// at the deadline still answers, with TIMEOUT, instead of being asked for no time at all).
  double Seconds() const {
    if (deadline == std::chrono::steady_clock::time_point::max()) return time_limit;
    const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    return std::min(time_limit, std::max(1e-3, left));
  }
};

/// One planner for problems of type `ProblemT`, which names its `Solution` (a struct whose
/// `status` is a QueryStatus).
template <typename ProblemT>
class Planner {
 public:
  using Problem = ProblemT;
  using Solution = typename ProblemT::Solution;
  virtual ~Planner() = default;
  /// The name requests use ("visibility_graph", "RRTConnect", ...).
  virtual const std::string& name() const = 0;
  /// Whether Solve spends its budget (a sampling planner runs until a solution or the time
  /// limit); cairnd runs those off the thread that answers quick queries.
  virtual bool spends_budget() const = 0;
  /// Plans `problem` (already validated) within `budget`.
  virtual Solution Solve(const Problem& problem, const PlanBudget& budget) const = 0;
};

/// Planners of one kind by name, in the order they were added. Immutable once built (the
/// registries are function-local statics), so any thread may look up.
template <typename PlannerT>
class PlannerRegistry {
 public:
  void Add(std::unique_ptr<PlannerT> planner) { planners_.push_back(std::move(planner)); }
  /// The planner called `name`; nullptr when there is none.
  const PlannerT* Find(std::string_view name) const {
    for (const auto& p : planners_)
      if (p->name() == name) return p.get();
    return nullptr;
  }
  /// The planner called `name`, or an error naming the known ones.
  Result<const PlannerT*> Get(std::string_view name) const {
    if (const PlannerT* p = Find(name)) return p;
    return Error{"unknown planner \"" + std::string(name) + "\"; known: " + List()};
  }
  std::vector<std::string> Names() const {
    std::vector<std::string> out;
    for (const auto& p : planners_) out.push_back(p->name());
    return out;
  }
  /// "visibility_graph, RRTConnect, ..." for messages.
  std::string List() const {
    std::string out;
    for (const auto& p : planners_) out += (out.empty() ? "" : ", ") + p->name();
    return out;
  }

 private:
  std::vector<std::unique_ptr<PlannerT>> planners_;
};

}  // namespace cairn::planning
