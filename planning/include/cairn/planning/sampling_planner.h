#pragma once
// OMPL as a second backend of crater-path queries (issue "Planner benchmarks"): sampling planners
// on the same grown obstacles as the visibility graph, with exact validity — a state is valid when
// it is not strictly inside a grown obstacle, a motion when ObstacleMap::SegmentClear holds for the
// whole segment (the predicate the visibility graph itself uses), not OMPL's discretised checking —
// so every OMPL path keeps the full robot radius from every crater, like the exact one. OMPL stays
// behind this header (no OMPL types in it).
#include <string>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/planning/obstacle_map.h"
#include "cairn/planning/visibility_graph.h"

namespace cairn::planning {

/// The space a problem is planned in: "R2" (points), or "dubins" / "reeds_shepp" (SE(2) poses of a
/// car with a minimum turning radius, forward only / forward and reverse), with the headings at
/// start and goal.
struct StateSpaceSpec {
  std::string kind = "R2";
  double turning_radius = 0;  // [m], > 0 for the curved spaces
  double start_yaw = 0, goal_yaw = 0;  // [rad]
};
/// Empty when `spec` is usable; else what is wrong, naming the choices.
std::string CheckStateSpace(const StateSpaceSpec& spec);

/// The chord tolerance of curved motions [m]: a Dubins or Reeds-Shepp motion is checked as the
/// polyline through points of it this close to the curve (sagitta), each segment exactly.
inline constexpr double kCurveChordTolerance = 0.02;

struct SamplingPlannerOptions {
  std::string planner = "RRTConnect";  // one of SamplingPlannerNames()
  double time_limit = 1.0;             // wall time OMPL may spend [s], (0, 3600]
  unsigned seed = 1;                   // OMPL's RNG seed (> 0)
  bool simplify = false;               // OMPL's PathSimplifier (shortcuts + smoothing) on the result
  /// "R2" (default), "dubins" or "reeds_shepp" with `turning_radius` [m] and the headings at start
  /// and goal [rad]: curvature-limited paths a car-like vehicle can drive. Curved paths come back
  /// as polylines through points of the curve at most 0.02 m from it (kCurveChordTolerance), with
  /// the curve's length; their motions are checked as such polylines, so the obstacles should be
  /// grown by the robot radius + 2 x 0.02 m for the curve to keep the full radius.
  std::string state_space = "R2";
  double turning_radius = 0;
  double start_yaw = 0, goal_yaw = 0;
};

/// The OMPL geometric planners a path query may name.
const std::vector<std::string>& SamplingPlannerNames();
/// "RRTConnect, RRTstar, ..." for error messages.
std::string SamplingPlannerList();

/// Ok when `planner` is one of SamplingPlannerNames(), time_limit in (0, 3600] s and seed > 0; else
/// what is wrong, the known planners listed after `also_known` (e.g. "visibility_graph, ").
Status CheckSamplingRequest(const std::string& planner, double time_limit, unsigned seed,
                            const std::string& also_known = "");

/// Plans start -> goal among `map`'s obstacles in R² (bounds: the obstacles, start and goal, with a
/// margin). OK with an exact solution; TIMEOUT (best length found in the message) when OMPL found
/// none, or only an approximate one, within the time limit — sampling cannot prove NO_PATH; the
/// collision statuses for a start or goal inside an obstacle; INVALID_REQUEST for an unknown
/// planner or bad options. Reproducible for a given seed when the planner stops at its first
/// solution (RRTConnect, PRM-first, ...); anytime planners return what they reached at the time
/// limit. OMPL's global RNG seeding is not thread-safe, so calls are serialised.
PathResult PlanWithOmpl(const ObstacleMap& map, Vec2 start, Vec2 goal, const SamplingPlannerOptions& options);

}  // namespace cairn::planning
