#include "cairn/geometry/manipulability_map.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <random>

namespace cairn::geometry {

std::optional<DexterityMeasure> ParseDexterityMeasure(const std::string& name) {
  if (name == "condition" || name == "condition_number") return DexterityMeasure::kConditionNumber;
  if (name == "manipulability") return DexterityMeasure::kManipulability;
  if (name == "sigma_min") return DexterityMeasure::kSigmaMin;
  return std::nullopt;
}

const char* ToString(DexterityMeasure m) {
  switch (m) {
    case DexterityMeasure::kConditionNumber: return "condition";
    case DexterityMeasure::kManipulability: return "manipulability";
    case DexterityMeasure::kSigmaMin: return "sigma_min";
  }
  return "?";
}

namespace {
Eigen::VectorXd SingularValues(const Eigen::MatrixXd& J) { return Eigen::JacobiSVD<Eigen::MatrixXd>(J).singularValues(); }
}  // namespace

double Dexterity(const Eigen::MatrixXd& J, DexterityMeasure m) {
  const Eigen::VectorXd s = SingularValues(J);
  if (s.size() == 0) return 0;
  switch (m) {
    case DexterityMeasure::kConditionNumber:
      return s[s.size() - 1] > 0 ? s[0] / s[s.size() - 1] : std::numeric_limits<double>::infinity();
    case DexterityMeasure::kManipulability: return s.prod();
    case DexterityMeasure::kSigmaMin: return s[s.size() - 1];
  }
  return 0;
}

namespace {
constexpr double kValleyRatio = 0.05;
}  // namespace

JointGridMap ComputeJointGridMap(const TaskJacobianFn& jacobian, const Eigen::VectorXd& q_fixed,
                                 const JointGridSpec& spec) {
  JointGridMap out;
  out.spec = spec;
  out.value.resize(spec.cells_j, spec.cells_i);
  out.sigma_ratio.resize(spec.cells_j, spec.cells_i);
  Eigen::MatrixXd det = Eigen::MatrixXd::Zero(spec.cells_j, spec.cells_i);
  bool square = true;
  Eigen::VectorXd q = q_fixed;
  for (int b = 0; b < spec.cells_j; ++b) {
    q[spec.joint_j] = spec.lo_j + (b + 0.5) * (spec.hi_j - spec.lo_j) / spec.cells_j;
    for (int a = 0; a < spec.cells_i; ++a) {
      q[spec.joint_i] = spec.lo_i + (a + 0.5) * (spec.hi_i - spec.lo_i) / spec.cells_i;
      const Eigen::MatrixXd J = jacobian(q);
      const Eigen::VectorXd s = SingularValues(J);
      out.sigma_ratio(b, a) = s[0] > 0 ? s[s.size() - 1] / s[0] : 0;
      switch (spec.measure) {
        case DexterityMeasure::kConditionNumber:
          out.value(b, a) = s[s.size() - 1] > 0 ? s[0] / s[s.size() - 1] : std::numeric_limits<double>::infinity();
          break;
        case DexterityMeasure::kManipulability: out.value(b, a) = s.prod(); break;
        case DexterityMeasure::kSigmaMin: out.value(b, a) = s[s.size() - 1]; break;
      }
      square = square && J.rows() == J.cols();
      if (J.rows() == J.cols()) det(b, a) = J.determinant();
    }
  }
  for (int b = 0; b < spec.cells_j; ++b)
    for (int a = 0; a < spec.cells_i; ++a) {
      const auto& r = out.sigma_ratio;
      bool singular = r(b, a) < 1e-9;
      if (square) {
        const double d = det(b, a);
        if (a + 1 < spec.cells_i && d * det(b, a + 1) < 0) singular = true;
        if (b + 1 < spec.cells_j && d * det(b + 1, a) < 0) singular = true;
      } else if (r(b, a) < kValleyRatio) {
        // No determinant to change sign: a singular curve between grid points shows as a valley
        // of sigma_min / sigma_max across it.
        const bool valley_i = a > 0 && a + 1 < spec.cells_i && r(b, a) <= r(b, a - 1) && r(b, a) <= r(b, a + 1);
        const bool valley_j = b > 0 && b + 1 < spec.cells_j && r(b, a) <= r(b - 1, a) && r(b, a) <= r(b + 1, a);
        singular = singular || valley_i || valley_j;
      }
      if (singular) out.singular_cells.push_back({a, b});
    }
  return out;
}

TaskJacobianFn ChainTaskJacobian(const SerialChain& chain, std::vector<int> rows) {
  return [chain, rows](const Eigen::VectorXd& q) {
    const Eigen::MatrixXd J = Jacobian(chain, q, chain.dof(), 0);
    Eigen::MatrixXd Jt(rows.size(), J.cols());
    for (size_t r = 0; r < rows.size(); ++r) Jt.row(r) = J.row(rows[r]);
    return Jt;
  };
}

namespace {
Eigen::Vector3d MirrorNormal(double t1, double t2) {
  return {std::cos(t1) * std::cos(t2), std::sin(t1) * std::cos(t2), -std::sin(t2)};  // eq. 3.2
}
}  // namespace

Eigen::Vector3d LaserTrackerPosition(const Eigen::Vector3d& q, const Eigen::Vector3d& b_i) {
  const Eigen::Vector3d bc = MirrorNormal(q[1], q[2]);
  return -q[0] * (2 * bc * bc.transpose() - Eigen::Matrix3d::Identity()) * b_i;
}

Eigen::Matrix3d LaserTrackerJacobian(const Eigen::Vector3d& q, const Eigen::Vector3d& b_i) {
  const double l = q[0], t1 = q[1], t2 = q[2];
  const Eigen::Vector3d bc = MirrorNormal(t1, t2);
  const Eigen::Vector3d dbc1(-std::sin(t1) * std::cos(t2), std::cos(t1) * std::cos(t2), 0);                 // 4.5a
  const Eigen::Vector3d dbc2(-std::cos(t1) * std::sin(t2), -std::sin(t1) * std::sin(t2), -std::cos(t2));  // 4.5b
  Eigen::Matrix3d J;
  J.col(0) = -(2 * bc * bc.transpose() - Eigen::Matrix3d::Identity()) * b_i;                 // 4.4a
  J.col(1) = -2 * l * (dbc1 * bc.transpose() + bc * dbc1.transpose()) * b_i;                  // 4.4b
  J.col(2) = -2 * l * (dbc2 * bc.transpose() + bc * dbc2.transpose()) * b_i;
  return J;
}

std::vector<ReachableSample> SampleReachableSet(const SerialChain& chain, const std::vector<int>& rows,
                                                DexterityMeasure measure, int samples, unsigned seed) {
  std::mt19937 rng(seed);
  const auto J = ChainTaskJacobian(chain, rows);
  std::vector<ReachableSample> out;
  out.reserve(samples);
  Eigen::VectorXd q(chain.dof());
  for (int s = 0; s < samples; ++s) {
    for (int i = 0; i < chain.dof(); ++i) {
      double lo, hi;
      if (!chain.limits.empty()) std::tie(lo, hi) = chain.limits[i];
      else if (chain.joints[i].type == JointType::kRevolute) lo = -M_PI, hi = M_PI;
      else lo = 0, hi = 1;
      q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    out.push_back({ForwardKinematics(chain, q).translation(), Dexterity(J(q), measure)});
  }
  return out;
}

}  // namespace cairn::geometry
