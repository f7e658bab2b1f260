#pragma once
// Numerical inverse kinematics for any DH chain: damped least squares (Levenberg-Marquardt) on
// the pose error twist with the geometric Jacobian, joint limits enforced by clamping. Used for
// the interception pose of Allen et al.'s Figure 11 (T6 solved from the transform equation).
#include <Eigen/Geometry>

#include "cairn/geometry/serial_chain.h"

namespace cairn::geometry {

struct IkOptions {
  int max_iterations = 200;
  double position_tolerance = 1e-6;     // m
  double orientation_tolerance = 1e-6;  // rad
  double damping = 1e-2;                // lambda of (J J^T + lambda^2 I)
};

struct IkResult {
  bool converged = false;
  Eigen::VectorXd q;
  double position_error = 0, orientation_error = 0;
  int iterations = 0;
};

/// Solves ForwardKinematics(chain, q) = X_0E_target from `q_seed`; the result is within the
/// chain's limits (when given) whether or not it converged.
IkResult SolveIk(const SerialChain& chain, const Eigen::Isometry3d& X_0E_target, const Eigen::VectorXd& q_seed,
                 const IkOptions& options = {});

}  // namespace cairn::geometry
