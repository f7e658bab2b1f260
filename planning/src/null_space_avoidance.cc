#include "cairn/planning/null_space_avoidance.h"
#include "cairn/geometry/polygon.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <sstream>

namespace cairn::planning {
namespace {

// Three-row case (every point and position task): closed-form 3x3 eigen-decomposition.
template <typename InvertEigenvalue>
Eigen::MatrixXd ThreeRowInverse(const Eigen::MatrixXd& A, InvertEigenvalue invert) {
  const Eigen::Matrix3d AAt = A * A.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(AAt);
  const Eigen::Vector3d l = es.eigenvalues();
  const Eigen::Vector3d inv(invert(l[0], l.maxCoeff()), invert(l[1], l.maxCoeff()), invert(l[2], l.maxCoeff()));
  const Eigen::Matrix3d& V = es.eigenvectors();
  return A.transpose() * (V * inv.asDiagonal() * V.transpose());
}

}  // namespace

Eigen::MatrixXd WidePseudoInverse(const Eigen::MatrixXd& A, double reference_scale) {
  if (A.rows() == 3) {
    const double ref2 = reference_scale * reference_scale;
    return ThreeRowInverse(A, [ref2](double l, double lmax) {
      lmax = std::max(lmax, ref2);
      return l > 1e-12 * lmax && l > 0 ? 1.0 / l : 0.0;
    });
  }
  const Eigen::MatrixXd AAt = A * A.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(AAt);
  const Eigen::VectorXd& l = es.eigenvalues();
  const double lmax = std::max(l.size() ? l.maxCoeff() : 0.0, reference_scale * reference_scale);
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(l.size());
  for (int i = 0; i < l.size(); ++i)
    if (l[i] > 1e-12 * lmax && l[i] > 0) inv[i] = 1.0 / l[i];
  const Eigen::MatrixXd& V = es.eigenvectors();
  return A.transpose() * (V * inv.asDiagonal() * V.transpose());
}

Eigen::MatrixXd DampedWidePseudoInverse(const Eigen::MatrixXd& A, double sigma0, double lambda_max) {
  const double s0sq = sigma0 * sigma0, lm2 = lambda_max * lambda_max;
  auto invert = [s0sq, lm2](double l, double lmax) {
    const double sig2 = std::max(l, 0.0);
    const double lambda2 = sig2 < s0sq ? (1.0 - sig2 / s0sq) * lm2 : 0.0;
    // Undamped directions at round-off level of A are dropped, as in WidePseudoInverse.
    if (lambda2 == 0 && !(sig2 > 1e-12 * lmax)) return 0.0;
    return sig2 + lambda2 > 0 ? 1.0 / (sig2 + lambda2) : 0.0;
  };
  if (A.rows() == 3) return ThreeRowInverse(A, invert);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(A * A.transpose());
  const Eigen::VectorXd& l = es.eigenvalues();
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(l.size());
  for (int i = 0; i < l.size(); ++i) inv[i] = invert(l[i], l.maxCoeff());
  const Eigen::MatrixXd& V = es.eigenvectors();
  return A.transpose() * (V * inv.asDiagonal() * V.transpose());
}

Eigen::VectorXd RedundancyResolution(const Eigen::MatrixXd& J, const Eigen::VectorXd& xe, const Eigen::VectorXd& z) {
  const Eigen::MatrixXd Jp = WidePseudoInverse(J);
  return Jp * xe + z - Jp * (J * z);
}

std::vector<ObstaclePoint> ObstaclePointsFromSkin(const geometry::SerialChain&,
                                                  const std::vector<Eigen::Isometry3d>& X_0F,
                                                  const std::vector<SkinReading>& readings, double max_range) {
  std::vector<ObstaclePoint> out;
  for (const auto& r : readings) {
    if (!(r.range < max_range)) continue;
    const Eigen::Isometry3d& X = X_0F[r.link];
    ObstaclePoint o;
    o.link = r.link;
    o.p_0 = X * r.p_L;
    o.obstacle_0 = o.p_0 + X.linear() * r.n_L.normalized() * r.range;
    o.distance = r.range;
    out.push_back(o);
  }
  return out;
}

Status ValidateAvoidance(const geometry::SerialChain& chain, const Eigen::VectorXd& q,
                         const Eigen::VectorXd& xe, TaskKind task,
                         const std::vector<ObstaclePoint>& obstacles,
                         const AvoidanceGains& g) {
  CAIRN_RETURN_IF_ERROR(geometry::ValidateChain(chain));
  CAIRN_RETURN_IF_ERROR(geometry::ValidateJointVector(chain, q));
  const int m = task == TaskKind::kPosition ? 3 : 6;
  if (xe.size() != m)
    return Error{"desired end-effector velocity has " + std::to_string(xe.size()) + " entries, the task needs " +
           std::to_string(m)};
  if (!xe.allFinite()) return Error{"desired end-effector velocity is not finite"};
  for (size_t i = 0; i < obstacles.size(); ++i) {
    const auto& o = obstacles[i];
    if (o.link < 1 || o.link > chain.dof())
      return Error{"obstacle " + std::to_string(i) + ": link " + std::to_string(o.link) + " is not in 1.." +
             std::to_string(chain.dof())};
    if (!o.p_0.allFinite() || !o.obstacle_0.allFinite() || !std::isfinite(o.distance))
      return Error{"obstacle " + std::to_string(i) + " has non-finite coordinates or distance"};
  }
  for (auto [name, v] : {std::pair<const char*, double>{"sensing_range", g.sensing_range},
                         {"threshold", g.threshold}, {"avoid_speed", g.avoid_speed}, {"k_gain", g.k_gain},
                         {"damping_sigma", g.damping_sigma}, {"damping_max", g.damping_max}})
    if (!std::isfinite(v) || v < 0) return Error{std::string(name) + " = " + geometry::FullPrecision(v) + " must be finite and >= 0"};
  if (!(g.threshold < g.sensing_range))
    return Error{"threshold " + geometry::FullPrecision(g.threshold) + " must be below sensing_range " + geometry::FullPrecision(g.sensing_range)};
  return Status();
}

NullSpaceStep ComputeNullSpaceStep(const geometry::SerialChain& chain, const Eigen::VectorXd& q,
                                   const Eigen::VectorXd& xe, TaskKind task,
                                   const std::vector<ObstaclePoint>& obstacles, const AvoidanceGains& g) {
  const int n = chain.dof();
  const auto X_0F = geometry::FramePoses(chain, q);
  const Eigen::MatrixXd J_full = geometry::JacobianFromFrames(chain, X_0F, n, 0);
  const Eigen::MatrixXd Je = task == TaskKind::kPosition ? Eigen::MatrixXd(J_full.topRows(3)) : J_full;
  const Eigen::MatrixXd Je_pinv = WidePseudoInverse(Je);
  const Eigen::VectorXd q_task = Je_pinv * xe;  // eq. 3, minimum-norm part
  Eigen::MatrixXd N = -Je_pinv * Je;            // I - Je+ Je
  N.diagonal().array() += 1.0;

  NullSpaceStep out;
  out.qdot = q_task;
  out.min_clearance = std::numeric_limits<double>::infinity();
  for (const auto& o : obstacles) {
    out.min_clearance = std::min(out.min_clearance, o.distance);
    if (!(o.distance < g.sensing_range)) continue;
    ++out.obstacles_used;
    // xo: away from the obstacle, with a magnitude that grows as the reading does (1D/1).
    Eigen::Vector3d away = o.p_0 - o.obstacle_0;
    const double len = away.norm();
    away = len > 1e-12 ? Eigen::Vector3d(away / len) : Eigen::Vector3d::UnitZ();
    const double closeness = std::clamp((g.sensing_range - o.distance) / g.sensing_range, 0.0, 1.0);
    const Eigen::Vector3d xo = g.avoid_speed * closeness * away;
    const Eigen::MatrixXd Jo = geometry::PointJacobian(chain, X_0F, o.link, o.p_0);
    const Eigen::Vector3d residual = xo - Jo * q_task;
    out.qdot += DampedWidePseudoInverse(Jo * N, g.damping_sigma, g.damping_max) * residual;  // eqs. 8, 10
    if (o.distance < g.threshold) {                    // eq. 9: mode 3
      const double k = g.k_gain * (g.threshold - o.distance) / g.threshold;
      out.qdot += k * Jo.transpose() * residual;
      out.mode = AvoidanceMode::kAvoid;
    } else if (out.mode == AvoidanceMode::kMoveToGoal) {
      out.mode = AvoidanceMode::kUseRedundancy;
    }
  }
  out.task_residual = (Je * out.qdot - xe).norm();
  return out;
}

}  // namespace cairn::planning
