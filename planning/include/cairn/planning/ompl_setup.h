#pragma once
// OMPL problems on Cairn's worlds, for code that drives OMPL itself (ompl::tools::Benchmark in
// `cairn bench-planners`, users' own OMPL code). Opt-in like ompl_visibility_graph.h: it includes
// OMPL. PlanWithOmpl (sampling_planner.h) is built on these.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include <ompl/base/Planner.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>

#include "cairn/geometry/serial_chain.h"
#include "cairn/planning/arm_world.h"
#include "cairn/planning/obstacle_map.h"
#include "cairn/planning/sampling_planner.h"  // StateSpaceSpec

namespace cairn::planning {

/// start -> goal in R² among `map`'s grown obstacles: bounds around the obstacles, start and goal
/// with a margin of a tenth of the extent (at least 1 m); exact validity (a state is valid when not
/// strictly inside a grown obstacle, a motion when ObstacleMap::SegmentClear holds for the whole
/// segment); the path-length objective. `map` must outlive the setup.
std::unique_ptr<ompl::geometric::SimpleSetup> MakeR2Setup(const ObstacleMap& map, Vec2 start, Vec2 goal);
/// The same in `spec`'s space (R2: MakeR2Setup). Curved motions are valid when the polyline through
/// points of the curve at most kCurveChordTolerance from it is clear (segment by segment, exactly):
/// the curve itself then keeps within kCurveChordTolerance of the map's clearance, so callers that
/// need the full robot radius grow the obstacles by radius + 2 kCurveChordTolerance (the second for
/// the dense polyline DensePath returns).
std::unique_ptr<ompl::geometric::SimpleSetup> MakeSetup(const ObstacleMap& map, Vec2 start, Vec2 goal,
                                                        const StateSpaceSpec& spec);
/// The path's curve as a polyline with points at most `chord` from it (states only, for R²).
std::vector<Vec2> DensePath(const ompl::geometric::PathGeometric& path, const StateSpaceSpec& spec,
                            double chord = kCurveChordTolerance);

/// A planner by name: "visibility_graph" (OmplVisibilityGraph on `map`) or one of
/// SamplingPlannerNames(); nullptr for an unknown name.
ompl::base::PlannerPtr MakePlanner(const std::string& name, const ompl::base::SpaceInformationPtr& si,
                                   const ObstacleMap& map);

/// One of SamplingPlannerNames() on any space; nullptr for an unknown name.
ompl::base::PlannerPtr MakeSamplingPlanner(const std::string& name, const ompl::base::SpaceInformationPtr& si);

/// q_start -> q_goal in the joint space of `chain` (JointBounds' box) among `world`'s obstacles:
/// a state is valid when every capsule keeps `clearance`, a motion when the conservative
/// advancement of arm_motion_planner.h certifies it; the joint-space path-length objective.
/// `chain` and `world` must outlive the setup.
std::unique_ptr<ompl::geometric::SimpleSetup> MakeArmSetup(const geometry::SerialChain& chain, const ArmWorld& world,
                                                           const Eigen::VectorXd& q_start, const Eigen::VectorXd& q_goal,
                                                           double clearance, double default_radius = 0.04);
/// The joint vector of a MakeArmSetup state.
Eigen::VectorXd JointState(const ompl::base::State* state, int dof);

/// Whether `planner` keeps undirected edges (PRM, PRM*, LazyPRM*) and so may walk a motion checked
/// a -> b from b to a.
bool WalksEdgesBothWays(const std::string& planner);
/// For MakeSetup's curved spaces whose motions are not reversible (Dubins): whether a motion must
/// be clear both ways. Set it for the planners that WalksEdgesBothWays before they plan.
void CheckMotionsBothWays(const ompl::base::SpaceInformationPtr& si, bool both);

/// The least turning radius of a curved space, as a fraction of the problem's extent (the
/// diagonal of MakeSetup's plane bounds). Curve checks step sqrt(8 R chord): a radius of 1e-300 m
/// made one motion check take forever and held OMPL (and cairnd's planners) with it.
inline constexpr double kMinTurningRadiusOfExtent = 1e-4;
/// "" when `spec`'s turning radius is at least kMinTurningRadiusOfExtent of the extent of the
/// problem start -> goal among `map`; else why not.
std::string CheckTurningRadiusForExtent(const StateSpaceSpec& spec, const ObstacleMap& map, Vec2 start, Vec2 goal);

/// An OMPL path of R² states through `points` (for planners that answer with a polyline).
std::shared_ptr<ompl::geometric::PathGeometric> PathThrough(const ompl::base::SpaceInformationPtr& si,
                                                            const std::vector<Vec2>& points);

/// (x, y) of an R² state of MakeR2Setup's space.
Vec2 R2State(const ompl::base::State* state);
/// (x, y) of a state of either kind of space.
Vec2 PlanarPosition(const ompl::base::State* state, const StateSpaceSpec& spec);

}  // namespace cairn::planning
