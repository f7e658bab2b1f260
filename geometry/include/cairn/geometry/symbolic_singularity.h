#pragma once
// Symbolic Jacobians, task-space minors and the manipulator's surface of singularity (Doty 2B/1;
// Ling & Huang 2B/3), computed with GiNaC. GiNaC stays inside one translation unit: this header
// only speaks strings.
//
// Variables: for revolute joint i (1-based, as in the papers) c<i> = cos(theta_i) and
// s<i> = sin(theta_i) of the total joint angle (DH theta plus q_i); for prismatic joint i, d<i> is
// the total offset (DH d plus q_i). Fixed DH parameters are numbers (multiples of pi/2 exactly) or
// names ("a2"), which are parameters assumed non-zero.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/geometry/serial_chain.h"

namespace cairn::geometry {

/// A DH entry as text: a number ("0.5", "1.5707963267948966") or a parameter name ("a2").
struct SymbolicDhJoint {
  JointType type = JointType::kRevolute;
  std::string d = "0", theta = "0", a = "0", alpha = "0";
};

struct SymbolicMinor {
  std::vector<int> rows;                // kept twist rows
  std::string expr;                     // det of the n x n minor, simplified and factored
  std::vector<std::string> zero_factors;  // factors that can vanish within the joint limits
  bool identically_zero = false;
};

struct SymbolicSingularity {
  std::vector<std::vector<std::string>> jacobian;  // 6 x n
  std::vector<SymbolicMinor> minors;               // all C(6, n), n <= 6
  std::string det_weighted;  // det(J^T S^2 J) = sum_r det(J_r)^2 prod x_i, x_i = xi_i^2
  /// The manipulator surface of singularity: alternatives joined by " or ", each written as a sum
  /// of squares "= 0" as in 2B/1 eq. 2-9; "none" when J never loses rank; "all" when it always does.
  std::string surface;
  std::vector<std::vector<std::string>> surface_sets;  // the factors that vanish together
};

/// Joints + distinct named constants a chain may have for symbolic analysis (a work budget:
/// GiNaC's expressions swell with every name).
inline constexpr int kMaxSymbolicUnknowns = 10;

/// `limits` (optional, per joint, on q) exclude factors that cannot vanish (e.g. d2 = 0 when
/// joint 2 is prismatic with q in [0.2, 1]). `point_frame`/`expressed_frame` as in Jacobian().
/// An error for chains it cannot handle (n > 6, bad expressions).
Result<SymbolicSingularity> AnalyzeSingularitySymbolic(
    const std::vector<SymbolicDhJoint>& joints, const std::vector<std::pair<double, double>>& limits,
    int point_frame, int expressed_frame);

/// Numeric value of an expression produced above, given values for its symbols.
Result<double> EvaluateSymbolic(const std::string& expr, const std::map<std::string, double>& values);

}  // namespace cairn::geometry
