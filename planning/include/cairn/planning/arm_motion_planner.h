#pragma once
// Arm motion planning (issue "Planner benchmarks", item 4): OMPL's geometric planners in the
// joint space of a DH chain, a state valid when every link capsule keeps `clearance` from every
// obstacle of an ArmWorld (FCL against the OctoMap, crater columns and boxes; spheres in closed
// form). Motions are certified, not sampled: along a straight joint-space segment no point of a
// link axis moves farther than SweepBound (sum over joints of |dq_k| times the reach beyond joint
// k), and clearance changes no faster than the points move, so a segment whose end clearances
// cover the bound is clear everywhere; others are bisected. Every accepted motion is therefore
// collision-free, not just its samples. OMPL stays behind this header.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "cairn/geometry/serial_chain.h"
#include "cairn/planning/arm_world.h"
#include "cairn/planning/planner.h"
#include "cairn/common/query_status.h"

namespace cairn::planning {

struct ArmPlanOptions {
  std::string planner = "RRTConnect";  // one of SamplingPlannerNames()
  double time_limit = 1.0;             // wall time OMPL may spend [s], (0, 3600]
  unsigned seed = 1;                   // OMPL's RNG seed (> 0)
  bool simplify = false;               // OMPL's PathSimplifier on an exact solution
  double clearance = 0;                // capsule surface to obstacle, required everywhere [m]
  double default_radius = 0.04;        // capsule radius of links the chain gives none [m]
  /// The reply's re-check: states along the path no farther apart than this bound on the
  /// displacement of any arm point [m].
  double check_step = 0.005;
};

struct ArmPlanResult {
  QueryStatus status = QueryStatus::kInvalidRequest;
  std::string message;
  std::vector<Eigen::VectorXd> waypoints;  // q_start ... q_goal when status is kOk
  double length = 0;                       // joint-space length, sum of |q_{i+1} - q_i| [rad, m]
  double min_clearance = 0;                // smallest capsule clearance over the re-checked path [m]
  double planning_time = 0;                // OMPL's solve time [s]
  int checked_states = 0;                  // states of the dense re-check
};

/// Bound on how far any point of the link axes (frame origins and the segments between them)
/// moves along the straight joint-space segment qa -> qb: sum_k |dq_k| R_k, R_k the length of the
/// chain beyond joint k's axis for a revolute joint (sum of |o_j - o_{j-1}| over links j >= k,
/// the larger of the two ends for prismatic links), 1 for a prismatic joint.
double SweepBound(const geometry::SerialChain& chain, const Eigen::VectorXd& qa, const Eigen::VectorXd& qb);

/// The joint-space box the planner samples: the chain's limits, else [-pi, pi] for revolute and
/// [-1, 1] m for prismatic joints, widened to hold q_start and q_goal.
std::pair<Eigen::VectorXd, Eigen::VectorXd> JointBounds(const geometry::SerialChain& chain,
                                                        const Eigen::VectorXd& q_start, const Eigen::VectorXd& q_goal);

/// q_start -> q_goal in the joint space of `chain` among `world`'s obstacles (both outlive the
/// problem), planned by one of ArmPlanners() under planner.h's interface.
struct ArmMotionProblem {
  using Solution = ArmPlanResult;
  const geometry::SerialChain* chain = nullptr;
  const ArmWorld* world = nullptr;
  Eigen::VectorXd q_start, q_goal;
  unsigned seed = 1;  // OMPL's RNG seed (> 0)
  bool simplify = false;
  double clearance = 0, default_radius = 0.04, check_step = 0.005;  // as ArmPlanOptions
};
using ArmPlanner = Planner<ArmMotionProblem>;
/// The problem of planning `options`' request (the planner's name and time limit excepted).
ArmMotionProblem MakeArmProblem(const geometry::SerialChain& chain, const ArmWorld& world, const Eigen::VectorXd& q_start,
                                const Eigen::VectorXd& q_goal, const ArmPlanOptions& options);

/// OMPL's geometric planners (SamplingPlannerNames()) in joint space. Solve answers
/// START_IN_COLLISION / GOAL_IN_COLLISION for an end closer than the clearance, TIMEOUT without an
/// exact solution in the budget, else OK with the re-checked path.
const PlannerRegistry<ArmPlanner>& ArmPlanners();

/// Ok when the problem can be handed to a planner: a known planner, options in range, a valid
/// chain, joint vectors of its size, finite and within its limits; else the reason
/// (INVALID_REQUEST). Ends in collision are the planner's answer, not this check's.
Status CheckArmProblem(const geometry::SerialChain& chain, const Eigen::VectorXd& q_start, const Eigen::VectorXd& q_goal,
                       const ArmPlanOptions& options);

/// The refusals PlanArmMotion gives before planning (INVALID_REQUEST, START_IN_COLLISION,
/// GOAL_IN_COLLISION, as below); nullopt when the problem can be planned.
std::optional<ArmPlanResult> CheckArmPlan(const geometry::SerialChain& chain, const ArmWorld& world,
                                          const Eigen::VectorXd& q_start, const Eigen::VectorXd& q_goal,
                                          const ArmPlanOptions& options);

/// Plans q_start -> q_goal. OK with an exact solution (waypoints, length, the re-checked minimum
/// clearance); START_IN_COLLISION / GOAL_IN_COLLISION when an end is closer than `clearance`
/// (its clearance in the message); TIMEOUT when OMPL found no exact solution in the time limit;
/// INVALID_REQUEST for an unknown planner, bad options, or joint vectors of the wrong size, not
/// finite or outside the chain's limits. Reproducible for a seed with planners that stop at their
/// first solution. Serialised with the crater-path OMPL backend (OMPL's RNG seeding is global).
ArmPlanResult PlanArmMotion(const geometry::SerialChain& chain, const ArmWorld& world, const Eigen::VectorXd& q_start,
                            const Eigen::VectorXd& q_goal, const ArmPlanOptions& options);

}  // namespace cairn::planning
