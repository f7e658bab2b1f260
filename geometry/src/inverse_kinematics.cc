#include "cairn/geometry/inverse_kinematics.h"

#include <Eigen/LU>

namespace cairn::geometry {
namespace {

Eigen::Matrix<double, 6, 1> PoseError(const Eigen::Isometry3d& X, const Eigen::Isometry3d& target) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = target.translation() - X.translation();
  const Eigen::AngleAxisd aa(target.linear() * X.linear().transpose());
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

void Clamp(const SerialChain& c, Eigen::VectorXd* q) {
  if (c.limits.empty()) return;
  for (int i = 0; i < q->size(); ++i) (*q)[i] = std::clamp((*q)[i], c.limits[i].first, c.limits[i].second);
}

}  // namespace

IkResult SolveIk(const SerialChain& c, const Eigen::Isometry3d& target, const Eigen::VectorXd& seed,
                 const IkOptions& o) {
  IkResult r;
  r.q = seed;
  Clamp(c, &r.q);
  double lambda = o.damping;
  auto X = ForwardKinematics(c, r.q);
  auto e = PoseError(X, target);
  for (r.iterations = 0; r.iterations < o.max_iterations; ++r.iterations) {
    r.position_error = e.head<3>().norm();
    r.orientation_error = e.tail<3>().norm();
    if (r.position_error < o.position_tolerance && r.orientation_error < o.orientation_tolerance) {
      r.converged = true;
      return r;
    }
    const Eigen::MatrixXd J = Jacobian(c, r.q, c.dof(), 0);
    const Eigen::Matrix<double, 6, 6> A = J * J.transpose() + lambda * lambda * Eigen::Matrix<double, 6, 6>::Identity();
    Eigen::VectorXd q_new = r.q + J.transpose() * A.partialPivLu().solve(e);
    Clamp(c, &q_new);
    const auto X_new = ForwardKinematics(c, q_new);
    const auto e_new = PoseError(X_new, target);
    if (e_new.norm() < e.norm()) {  // accept, trust more
      r.q = q_new;
      e = e_new;
      lambda = std::max(1e-6, lambda * 0.5);
    } else {
      lambda = std::min(10.0, lambda * 4);
    }
  }
  r.position_error = e.head<3>().norm();
  r.orientation_error = e.tail<3>().norm();
  r.converged = r.position_error < o.position_tolerance && r.orientation_error < o.orientation_tolerance;
  return r;
}

}  // namespace cairn::geometry
