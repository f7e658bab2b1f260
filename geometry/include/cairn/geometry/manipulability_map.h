#pragma once
// Dexterity maps over two joints (the laser tracker's trackable-space map, Zhuang et al. 2B/2
// Fig. 5, generalised to any chain) and seeded joint-space sampling of the reachable set.
#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "cairn/geometry/serial_chain.h"

namespace cairn::geometry {

enum class DexterityMeasure {
  kConditionNumber,  // sigma_max / sigma_min (2B/2's tracking-ability measure; inf when singular)
  kManipulability,   // Yoshikawa: prod sigma_i = sqrt(det(J J^T)) for a wide J, sqrt(det(J^T J)) tall
  kSigmaMin,         // smallest singular value
};

std::optional<DexterityMeasure> ParseDexterityMeasure(const std::string& name);
const char* ToString(DexterityMeasure m);

/// Dimensionless measures need consistent units: the task rows are chosen by the caller
/// (e.g. only linear rows), as 2B/2 does with its l = 1 scaling.
double Dexterity(const Eigen::MatrixXd& J_task, DexterityMeasure m);

struct JointGridSpec {
  int joint_i = 0, joint_j = 1;  // 0-based joints swept (x: i, y: j)
  double lo_i = -M_PI, hi_i = M_PI, lo_j = -M_PI, hi_j = M_PI;
  int cells_i = 200, cells_j = 200;
  DexterityMeasure measure = DexterityMeasure::kConditionNumber;
};

struct JointGridMap {
  JointGridSpec spec;
  Eigen::MatrixXd value;        // cells_j x cells_i (row = j index), cell centres
  Eigen::MatrixXd sigma_ratio;  // sigma_min / sigma_max per cell
  /// Cells crossed by the singular curve: where det of the (square) task Jacobian changes sign
  /// against a neighbour; for non-square tasks, valleys of sigma_min/sigma_max below 0.05 (a
  /// local minimum across i or j); and anywhere sigma_min/sigma_max < 1e-9.
  std::vector<std::pair<int, int>> singular_cells;  // (i, j)
};

/// J(q) -> task Jacobian (any shape); q holds every joint, with the two swept ones overwritten.
using TaskJacobianFn = std::function<Eigen::MatrixXd(const Eigen::VectorXd& q)>;

JointGridMap ComputeJointGridMap(const TaskJacobianFn& jacobian, const Eigen::VectorXd& q_fixed,
                                 const JointGridSpec& spec);

/// The rows of `Jacobian(chain, q, n, 0)` listed in `rows` (0..5), at the tool point, base frame.
TaskJacobianFn ChainTaskJacobian(const SerialChain& chain, std::vector<int> rows);

/// Zhuang, Li & Roth 2B/2 ideal gimbal-mirror laser tracker: r_p = -l (2 b_c b_c^T - I) b_i
/// (eq. 4.2), b_c = [c1 c2, s1 c2, -s2] (eq. 3.2), joints q = [l, theta1, theta2];
/// J = [dr/dl, dr/dtheta1, dr/dtheta2] (eqs. 4.4-4.6).
Eigen::Vector3d LaserTrackerPosition(const Eigen::Vector3d& q, const Eigen::Vector3d& b_i);
Eigen::Matrix3d LaserTrackerJacobian(const Eigen::Vector3d& q, const Eigen::Vector3d& b_i);

struct ReachableSample {
  Eigen::Vector3d p_0;
  double value = 0;
};
/// `samples` seeded uniform draws inside the joint limits (+-pi for unlimited revolute joints,
/// [0, 1] m for unlimited prismatic ones) -> tool positions with the dexterity of the task rows.
std::vector<ReachableSample> SampleReachableSet(const SerialChain& chain, const std::vector<int>& rows,
                                                DexterityMeasure measure, int samples, unsigned seed);

}  // namespace cairn::geometry
