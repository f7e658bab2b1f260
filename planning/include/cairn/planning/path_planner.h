#pragma once
// Entry point for crater-field path queries: validation of user input, obstacle growth, a graph
// built once per (crater set, robot radius), and queries against it.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/geometry/obstacle_growth.h"
#include "cairn/planning/visibility_graph.h"

namespace cairn::planning {

/// Bounds on what one request may ask for; larger inputs are INVALID_REQUEST, not a slow death.
struct PlanningLimits {
  int max_craters = 10000;
  int max_total_vertices = 200000;
  double max_abs_coordinate = 1e7;  // [m]
  double max_robot_radius = 1e4;    // [m]
};

struct PathQuery {
  Vec2 start;
  Vec2 goal;
  double robot_radius = 0.0;      // radius of the circle circumscribing the vehicle [m]
  double chord_tolerance = 0.02;  // see geometry::GrowthOptions [m]
};

/// Checks sizes, finiteness and polygon validity; returns a message naming the first problem.
Status ValidateCraters(const std::vector<geometry::Ring>& craters,
                       const PlanningLimits& limits);
Status ValidateQuery(const PathQuery& query, const PlanningLimits& limits);

/// Grown obstacles and their visibility graph for one crater set and one robot radius.
/// Immutable after construction, so any number of threads may query it.
class PreparedWorld {
 public:
  /// `craters` must have passed ValidateCraters.
  PreparedWorld(std::vector<geometry::Ring> craters, geometry::GrowthOptions growth,
                VisibilityGraphOptions graph_options = {});
  const std::vector<geometry::Ring>& craters() const { return craters_; }
  const geometry::GrowthOptions& growth() const { return growth_; }
  const VisibilityGraph& graph() const { return *graph_; }
  PathResult Query(Vec2 start, Vec2 goal) const { return graph_->Query(start, goal); }

 private:
  std::vector<geometry::Ring> craters_;
  geometry::GrowthOptions growth_;
  std::unique_ptr<VisibilityGraph> graph_;
};

/// One-shot: validate, grow, build and query.
PathResult PlanPath(const PathQuery& query, const std::vector<geometry::Ring>& craters,
                    const PlanningLimits& limits = {});

}  // namespace cairn::planning
