#pragma once
// Serial kinematic chains from standard Denavit-Hartenberg tables (as in Doty 2B/1, Table 1-2):
// frame i is fixed to link i, X_{i-1,i} = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i); for a revolute
// joint q_i adds to theta_i, for a prismatic joint to d_i. Frame 0 is the base, frame n the end.
//
// Jacobians are geometric and built from the joint screws (Ling & Huang 2B/3): column i is the
// unit twist of joint i, [z_{i-1} x (p - o_{i-1}); z_{i-1}] for R, [z_{i-1}; 0] for P, referred to
// a point p and expressed in a frame. Rows are ordered [vx vy vz wx wy wz] (linear first, as in
// 2B/1's Jacobians; 2B/3 prints the angular rows first).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "cairn/common/result.h"

namespace cairn::geometry {

enum class JointType { kRevolute, kPrismatic };

struct DhJoint {
  JointType type = JointType::kRevolute;
  double d = 0, theta = 0, a = 0, alpha = 0;  // metres, radians
};

/// A link's collision shape: the capsule around the segment from frame i-1's origin to frame i's
/// origin (link i), with `radius` (metres). Zero-length links get a sphere.
struct LinkCapsule {
  double radius = 0;
};

struct SerialChain {
  std::vector<DhJoint> joints;
  std::vector<std::pair<double, double>> limits;  // empty or one [lo, hi] per joint
  std::vector<LinkCapsule> capsules;              // empty or one per link

  int dof() const { return static_cast<int>(joints.size()); }
};

/// Ok if the chain is usable: 1..64 joints, finite parameters, limits lo <= hi, radii >= 0.
Status ValidateChain(const SerialChain& chain);
/// Ok if q has one finite entry per joint.
Status ValidateJointVector(const SerialChain& chain, const Eigen::VectorXd& q,
                           const std::string& name = "q");

/// X_{i-1,i}(q_i) for joint i (1-based in the papers; 0-based here).
Eigen::Isometry3d DhTransform(const DhJoint& joint, double q);

/// Poses of frames 0..n in the base frame: X_0F[0] = identity, X_0F[n] = end frame.
std::vector<Eigen::Isometry3d> FramePoses(const SerialChain& chain, const Eigen::VectorXd& q);

/// End-effector (frame n) pose in the base frame.
Eigen::Isometry3d ForwardKinematics(const SerialChain& chain, const Eigen::VectorXd& q);

/// 6 x n Jacobian of the end link's twist referred to the origin of frame `point_frame` and
/// expressed in frame `expressed_frame` (both in 0..n). `Jacobian(c, q, n, 0)` is the usual
/// base-frame Jacobian at the tool point; `Jacobian(c, q, k, k)` is 2B/1's ^kJ_n.
Eigen::MatrixXd Jacobian(const SerialChain& chain, const Eigen::VectorXd& q, int point_frame,
                         int expressed_frame);
/// Same from precomputed frame poses (avoids recomputing FK in inner loops).
Eigen::MatrixXd JacobianFromFrames(const SerialChain& chain,
                                   const std::vector<Eigen::Isometry3d>& X_0F, int point_frame,
                                   int expressed_frame);

/// 3 x n Jacobian of the base-frame velocity of a point p_0 (base coordinates) rigidly attached
/// to link `link` (1..n; joints after that link do not move it).
Eigen::MatrixXd PointJacobian(const SerialChain& chain, const std::vector<Eigen::Isometry3d>& X_0F,
                              int link, const Eigen::Vector3d& p_0);

/// Central-difference Jacobian of the end link's twist at the origin of `point_frame`,
/// expressed in `expressed_frame`: the check for the analytic one.
Eigen::MatrixXd NumericJacobian(const SerialChain& chain, const Eigen::VectorXd& q, int point_frame,
                                int expressed_frame, double step = 1e-6);

/// The names of the six twist rows, in order.
const char* TwistRowName(int row);

}  // namespace cairn::geometry
