#include "cairn/geometry/serial_chain.h"
#include "cairn/geometry/polygon.h"

#include <cmath>
#include <sstream>

namespace cairn::geometry {

Status ValidateChain(const SerialChain& c) {
  if (c.joints.empty()) return Error{"chain has no joints"};
  if (c.joints.size() > 64) return Error{"chain has " + std::to_string(c.joints.size()) + " joints (at most 64)"};
  for (size_t i = 0; i < c.joints.size(); ++i) {
    const auto& j = c.joints[i];
    if (!std::isfinite(j.d) || !std::isfinite(j.theta) || !std::isfinite(j.a) || !std::isfinite(j.alpha))
      return Error{"joint " + std::to_string(i) + " has a non-finite DH parameter (d=" + FullPrecision(j.d) +
             ", theta=" + FullPrecision(j.theta) + ", a=" + FullPrecision(j.a) + ", alpha=" + FullPrecision(j.alpha) + ")"};
  }
  if (!c.limits.empty()) {
    if (c.limits.size() != c.joints.size())
      return Error{"limits has " + std::to_string(c.limits.size()) + " entries for " +
             std::to_string(c.joints.size()) + " joints"};
    for (size_t i = 0; i < c.limits.size(); ++i) {
      const auto [lo, hi] = c.limits[i];
      if (std::isnan(lo) || std::isnan(hi) || lo > hi)
        return Error{"limits[" + std::to_string(i) + "] = [" + FullPrecision(lo) + ", " + FullPrecision(hi) + "] is not an interval"};
    }
  }
  if (!c.capsules.empty()) {
    if (c.capsules.size() != c.joints.size())
      return Error{"capsules has " + std::to_string(c.capsules.size()) + " entries for " +
             std::to_string(c.joints.size()) + " links"};
    for (size_t i = 0; i < c.capsules.size(); ++i)
      if (!std::isfinite(c.capsules[i].radius) || c.capsules[i].radius < 0)
        return Error{"capsules[" + std::to_string(i) + "].radius = " + FullPrecision(c.capsules[i].radius) + " must be >= 0"};
  }
  return Status();
}

Status ValidateJointVector(const SerialChain& c, const Eigen::VectorXd& q,
                           const std::string& name) {
  if (q.size() != c.dof())
    return Error{name + " has " + std::to_string(q.size()) + " entries for " + std::to_string(c.dof()) + " joints"};
  for (int i = 0; i < q.size(); ++i)
    if (!std::isfinite(q[i])) return Error{name + "[" + std::to_string(i) + "] = " + FullPrecision(q[i]) + " is not finite"};
  return Status();
}

Eigen::Isometry3d DhTransform(const DhJoint& j, double q) {
  const double theta = j.theta + (j.type == JointType::kRevolute ? q : 0.0);
  const double d = j.d + (j.type == JointType::kPrismatic ? q : 0.0);
  const double ct = std::cos(theta), st = std::sin(theta), ca = std::cos(j.alpha), sa = std::sin(j.alpha);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() << ct, -st * ca, st * sa,  //
      st, ct * ca, -ct * sa,            //
      0, sa, ca;
  X.translation() << j.a * ct, j.a * st, d;
  return X;
}

std::vector<Eigen::Isometry3d> FramePoses(const SerialChain& c, const Eigen::VectorXd& q) {
  std::vector<Eigen::Isometry3d> X_0F(c.joints.size() + 1);
  X_0F[0] = Eigen::Isometry3d::Identity();
  for (size_t i = 0; i < c.joints.size(); ++i) X_0F[i + 1] = X_0F[i] * DhTransform(c.joints[i], q[i]);
  return X_0F;
}

Eigen::Isometry3d ForwardKinematics(const SerialChain& c, const Eigen::VectorXd& q) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (size_t i = 0; i < c.joints.size(); ++i) X = X * DhTransform(c.joints[i], q[i]);
  return X;
}

Eigen::MatrixXd JacobianFromFrames(const SerialChain& c, const std::vector<Eigen::Isometry3d>& X_0F,
                                   int point_frame, int expressed_frame) {
  const int n = c.dof();
  const Eigen::Vector3d p_0 = X_0F[point_frame].translation();
  const Eigen::Matrix3d R_k0 = X_0F[expressed_frame].linear().transpose();
  Eigen::MatrixXd J(6, n);
  for (int i = 0; i < n; ++i) {
    // Joint i moves about / along z of frame i (the papers' z_{i-1}).
    const Eigen::Vector3d z = X_0F[i].linear().col(2);
    if (c.joints[i].type == JointType::kRevolute) {
      J.block<3, 1>(0, i) = R_k0 * z.cross(p_0 - X_0F[i].translation());
      J.block<3, 1>(3, i) = R_k0 * z;
    } else {
      J.block<3, 1>(0, i) = R_k0 * z;
      J.block<3, 1>(3, i).setZero();
    }
  }
  return J;
}

Eigen::MatrixXd Jacobian(const SerialChain& c, const Eigen::VectorXd& q, int point_frame,
                         int expressed_frame) {
  return JacobianFromFrames(c, FramePoses(c, q), point_frame, expressed_frame);
}

Eigen::MatrixXd PointJacobian(const SerialChain& c, const std::vector<Eigen::Isometry3d>& X_0F, int link,
                              const Eigen::Vector3d& p_0) {
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3, c.dof());
  for (int i = 0; i < link; ++i) {
    const Eigen::Vector3d z = X_0F[i].linear().col(2);
    J.col(i) = c.joints[i].type == JointType::kRevolute ? Eigen::Vector3d(z.cross(p_0 - X_0F[i].translation()))
                                                        : z;
  }
  return J;
}

Eigen::MatrixXd NumericJacobian(const SerialChain& c, const Eigen::VectorXd& q, int point_frame,
                                int expressed_frame, double h) {
  const auto X_0F = FramePoses(c, q);
  const Eigen::Isometry3d X_0E = X_0F.back();
  const Eigen::Vector3d p_0 = X_0F[point_frame].translation();
  const Eigen::Matrix3d R_k0 = X_0F[expressed_frame].linear().transpose();
  Eigen::MatrixXd J(6, c.dof());
  for (int i = 0; i < c.dof(); ++i) {
    Eigen::VectorXd qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    const Eigen::Isometry3d Xp = ForwardKinematics(c, qp), Xm = ForwardKinematics(c, qm);
    // The point rigidly attached to the end link that sits at p_0 for q.
    const Eigen::Vector3d p_E = X_0E.inverse() * p_0;
    const Eigen::Vector3d v = (Xp * p_E - Xm * p_E) / (2 * h);
    const Eigen::Matrix3d W = (Xp.linear() - Xm.linear()) / (2 * h) * X_0E.linear().transpose();
    const Eigen::Vector3d w(0.5 * (W(2, 1) - W(1, 2)), 0.5 * (W(0, 2) - W(2, 0)), 0.5 * (W(1, 0) - W(0, 1)));
    J.block<3, 1>(0, i) = R_k0 * v;
    J.block<3, 1>(3, i) = R_k0 * w;
  }
  return J;
}

const char* TwistRowName(int row) {
  static const char* kNames[6] = {"vx", "vy", "vz", "wx", "wy", "wz"};
  return row >= 0 && row < 6 ? kNames[row] : "?";
}

}  // namespace cairn::geometry
