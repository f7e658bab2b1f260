#include "cairn/planning/path_planner.h"

#include <cmath>

#include "cairn/planning/path_planners.h"

namespace cairn::planning {

using geometry::FullPrecision;

Status ValidateCraters(const std::vector<geometry::Ring>& craters,
                       const PlanningLimits& limits) {
  if (static_cast<long long>(craters.size()) > limits.max_craters) {
    return Error{"too many craters: " + std::to_string(craters.size()) + " > limit " +
           std::to_string(limits.max_craters)};
  }
  long long total = 0;
  for (const auto& ring : craters) total += static_cast<long long>(ring.size());
  if (total > limits.max_total_vertices) {
    return Error{"too many crater vertices: " + std::to_string(total) + " > limit " +
           std::to_string(limits.max_total_vertices)};
  }
  for (size_t i = 0; i < craters.size(); ++i) {
    CAIRN_RETURN_IF_ERROR(geometry::ValidatePolygon(craters[i], static_cast<int>(i)));
    for (size_t k = 0; k < craters[i].size(); ++k) {
      const auto p = craters[i][k];
      if (std::abs(p.x) > limits.max_abs_coordinate || std::abs(p.y) > limits.max_abs_coordinate)
        return Error{"crater " + std::to_string(i) + " vertex " + std::to_string(k) + " " +
               FullPrecision(p) + " is outside |coordinate| <= " +
               FullPrecision(limits.max_abs_coordinate)};
    }
  }
  return Status();
}

Status ValidateQuery(const PathQuery& q, const PlanningLimits& limits) {
  if (!geometry::IsFinite(q.start)) return Error{"start is not finite: " + FullPrecision(q.start)};
  if (!geometry::IsFinite(q.goal)) return Error{"goal is not finite: " + FullPrecision(q.goal)};
  for (const auto& [name, p] : {std::pair{"start", q.start}, std::pair{"goal", q.goal}}) {
    if (std::abs(p.x) > limits.max_abs_coordinate || std::abs(p.y) > limits.max_abs_coordinate)
      return Error{std::string(name) + " " + FullPrecision(p) + " is outside |coordinate| <= " +
             FullPrecision(limits.max_abs_coordinate)};
  }
  if (!std::isfinite(q.robot_radius) || q.robot_radius < 0.0 ||
      q.robot_radius > limits.max_robot_radius) {
    return Error{"robot_radius must be finite and in [0, " + FullPrecision(limits.max_robot_radius) +
           "], got " + FullPrecision(q.robot_radius)};
  }
  if (!std::isfinite(q.chord_tolerance) || q.chord_tolerance <= 0.0) {
    return Error{"chord_tolerance must be finite and > 0, got " + FullPrecision(q.chord_tolerance)};
  }
  return Status();
}

PreparedWorld::PreparedWorld(std::vector<geometry::Ring> craters, geometry::GrowthOptions growth,
                             VisibilityGraphOptions graph_options)
    : craters_(std::move(craters)), growth_(growth) {
  auto grown = geometry::GrowObstaclesBefore(craters_, growth_, graph_options.deadline, graph_options.cancel);
  // Past the deadline already: an empty graph marked incomplete, so every query says TIMEOUT.
  if (!grown) graph_options.deadline = std::chrono::steady_clock::time_point::min();
  graph_ = std::make_unique<VisibilityGraph>(ObstacleMap(grown ? std::move(*grown) : std::vector<geometry::PolygonWithHoles>{}),
                                             graph_options);
}

PathResult PlanPath(const PathQuery& query, const std::vector<geometry::Ring>& craters,
                    const PlanningLimits& limits) {
  PathResult result;
  result.status = QueryStatus::kInvalidRequest;
  if (Status error = ValidateQuery(query, limits); !error.ok()) {
    result.message = error.message();
    return result;
  }
  if (Status error = ValidateCraters(craters, limits); !error.ok()) {
    result.message = error.message();
    return result;
  }
  PreparedWorld world(craters, {query.robot_radius, query.chord_tolerance});
  return world.Query(query.start, query.goal);
}

namespace detail {
namespace {

// A* on the reduced visibility graph (2A/1); the graph is the caller's, built once per crater set.
class VisibilityGraphPlanner final : public PathPlanner {
 public:
  const std::string& name() const override {
    static const std::string kName = "visibility_graph";
    return kName;
  }
  bool spends_budget() const override { return false; }
  bool needs_graph() const override { return true; }
  bool plans_in(std::string_view state_space) const override { return state_space == "R2"; }
  PathResult Solve(const PathProblem& problem, const PlanBudget&) const override {
    return problem.graph->Query(problem.start, problem.goal);
  }
};

}  // namespace

std::unique_ptr<PathPlanner> MakeVisibilityGraphPlanner() { return std::make_unique<VisibilityGraphPlanner>(); }

}  // namespace detail

const PlannerRegistry<PathPlanner>& PathPlanners() {
  static const PlannerRegistry<PathPlanner> registry = [] {
    PlannerRegistry<PathPlanner> r;
    r.Add(detail::MakeVisibilityGraphPlanner());
    for (const auto& name : SamplingPlannerNames()) r.Add(detail::MakeOmplPathPlanner(name));
    return r;
  }();
  return registry;
}

}  // namespace cairn::planning
