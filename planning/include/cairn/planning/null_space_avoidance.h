#pragma once
// Sensor-skin null-space obstacle avoidance for redundant arms (Wegerif et al. 1D/1, after
// Maciejewski & Klein 1985):
//   eq. 3   q' = Je+ xe + (I - Je+ Je) z
//   eq. 8   q' = Je+ xe + [Jo (I - Je+ Je)]+ (xo - Jo Je+ xe)
//   eq. 9   ... + k Jo^T (xo - Jo Je+ xe)        (printed "k J0 (...)": J0 is m x n and the
//                                                  bracket an m-vector, so it must be Jo^T)
//   eq. 10  the homogeneous term summed over several obstacle points.
// Modes (1D/1): 1 no obstacle in range -> move to the goal; 2 obstacle in range -> keep the task
// and use the redundancy; 3 obstacle closer than the threshold -> add the eq. 9 term, giving up the
// task as needed.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/geometry/serial_chain.h"

namespace cairn::planning {

/// The point of the arm closest to an obstacle (1D/1's "obstacle point"): `p_0` on link `link`
/// (1..n), `obstacle_0` the obstacle's nearest point, both in base coordinates.
struct ObstaclePoint {
  int link = 1;
  Eigen::Vector3d p_0 = Eigen::Vector3d::Zero();
  Eigen::Vector3d obstacle_0 = Eigen::Vector3d::Zero();
  double distance = 0;  // |p_0 - obstacle_0|, or the capsule-surface clearance
};

/// One sensing element of a skin (1D/1 sensorCell element): mounted on link `link` at `p_L`
/// looking along the unit `n_L` (link frame); `range` is its calibrated reading in metres.
struct SkinReading {
  int link = 1;
  Eigen::Vector3d p_L = Eigen::Vector3d::Zero();
  Eigen::Vector3d n_L = Eigen::Vector3d::UnitZ();
  double range = 0;
};

enum class TaskKind { kPosition, kPose };  // 3 linear rows, or all 6 twist rows, at the tool

struct AvoidanceGains {
  double sensing_range = 0.35;   // m: readings at or beyond are "no obstacle" (1993 sensorCell)
  double threshold = 0.08;       // m: closer is mode 3
  double avoid_speed = 0.2;      // m/s: |xo| at zero distance, falling linearly to 0 at range
  double k_gain = 5.0;           // eq. 9 gain per unit of (threshold - d) / threshold
  /// Near-singular [Jo (I - Je+ Je)] (the obstacle point can hardly move without moving the tool)
  /// would ask for unbounded joint rates; singular values below `damping_sigma` (m/rad) are
  /// damped smoothly up to `damping_max` (Chiaverini's selective damping; not in 1D/1). Above it
  /// the solution is exact.
  double damping_sigma = 0.05;
  double damping_max = 0.05;
};

enum class AvoidanceMode { kMoveToGoal = 1, kUseRedundancy = 2, kAvoid = 3 };

struct NullSpaceStep {
  Eigen::VectorXd qdot;
  AvoidanceMode mode = AvoidanceMode::kMoveToGoal;
  double task_residual = 0;  // |Je q' - xe|
  double min_clearance = 0;  // smallest obstacle distance considered (inf when none)
  int obstacles_used = 0;
};

/// Obstacle points from skin readings (readings at or beyond `max_range` are ignored).
std::vector<ObstaclePoint> ObstaclePointsFromSkin(const geometry::SerialChain& chain,
                                                  const std::vector<Eigen::Isometry3d>& X_0F,
                                                  const std::vector<SkinReading>& readings,
                                                  double max_range);

/// Ok when inputs are usable (sizes, finiteness, link indices, gains > 0, threshold < range).
Status ValidateAvoidance(const geometry::SerialChain& chain, const Eigen::VectorXd& q,
                         const Eigen::VectorXd& xe, TaskKind task,
                         const std::vector<ObstaclePoint>& obstacles,
                         const AvoidanceGains& gains);

/// One control step (eqs. 8-10). `xe` has 3 (position) or 6 (pose, [v; w]) entries, base frame.
NullSpaceStep ComputeNullSpaceStep(const geometry::SerialChain& chain, const Eigen::VectorXd& q,
                                   const Eigen::VectorXd& xe, TaskKind task,
                                   const std::vector<ObstaclePoint>& obstacles, const AvoidanceGains& gains);

/// Eq. 3: J+ xe + (I - J+ J) z (z any joint-rate vector, e.g. a gradient as in KDL's nso solver).
Eigen::VectorXd RedundancyResolution(const Eigen::MatrixXd& J, const Eigen::VectorXd& xe, const Eigen::VectorXd& z);

/// Pseudo-inverse of a short-and-wide (m <= 6 rows) matrix through the eigen-decomposition of
/// A A^T; singular values below 1e-6 of max(largest, `reference_scale`) are dropped (the
/// control-rate tolerance; the reference keeps round-off of a nearly-zero A from being inverted).
Eigen::MatrixXd WidePseudoInverse(const Eigen::MatrixXd& A, double reference_scale = 0);

/// A^T (A A^T + lambda(sigma)^2)^-1 per singular direction, lambda^2 = (1 - (sigma/sigma0)^2) lmax^2
/// below sigma0 and 0 above: exact where A is well conditioned, bounded near singularities.
Eigen::MatrixXd DampedWidePseudoInverse(const Eigen::MatrixXd& A, double sigma0, double lambda_max);

}  // namespace cairn::planning
