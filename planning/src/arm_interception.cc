#include "cairn/planning/arm_interception.h"

#include <Eigen/SVD>
#include <cmath>

#include "cairn/geometry/inverse_kinematics.h"

namespace cairn::planning {

ArmInterception EarliestArmInterception(const std::function<Eigen::Isometry3d(double)>& object_at,
                                        const ArmInterceptProblem& p) {
  ArmInterception out;
  Eigen::VectorXd seed = p.q_now;
  int unreachable = 0, singular = 0, too_slow = 0;
  const Eigen::Isometry3d S_W = p.X_WS.inverse(), T_M = p.X_MT.inverse();
  for (double t = 0; t <= p.horizon + 1e-12; t += p.dt) {
    const Eigen::Isometry3d X_WO = object_at(t);
    const Eigen::Isometry3d T6 = S_W * X_WO * p.X_OG * T_M;  // Figure 11 with Drive = I
    const auto ik = geometry::SolveIk(p.chain, T6, seed);
    if (!ik.converged) {
      ++unreachable;
      continue;
    }
    seed = ik.q;  // the next time's pose is close: warm start
    const double sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(geometry::Jacobian(p.chain, ik.q, p.chain.dof(), 0))
                             .singularValues()
                             .minCoeff();
    if (sigma < p.min_sigma) {
      ++singular;
      continue;
    }
    const double joint_time = (ik.q - p.q_now).cwiseAbs().maxCoeff() / p.max_joint_speed;
    if (joint_time > t) {
      ++too_slow;
      continue;
    }
    out.found = true;
    out.time = t;
    out.X_WO = X_WO;
    out.T6 = T6;
    out.q = ik.q;
    out.joint_time = joint_time;
    out.sigma_min = sigma;
    const Eigen::Vector3d x = X_WO.linear().col(0);
    out.gripper_yaw = std::atan2(x.y(), x.x());
    return out;
  }
  out.reason = "no feasible meeting within " + std::to_string(p.horizon) + " s (scanned every " +
               std::to_string(p.dt) + " s: " + std::to_string(unreachable) + " poses out of reach, " +
               std::to_string(singular) + " singular, " + std::to_string(too_slow) + " too far for the joint speed)";
  return out;
}

}  // namespace cairn::planning
