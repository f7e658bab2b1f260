#pragma once
// Singularity analysis of non-redundant chains (Doty 2B/1): the rank of J, every n x n minor
// (one per n-dimensional task space: the kept twist rows), and det(J^T S^2 J) by the
// Binet-Cauchy theorem, sum_r det(J_r)^2 prod_{i in r} xi_i^2 (2B/1 eq. 2-2).
#include <Eigen/Core>
#include <string>
#include <vector>

namespace cairn::geometry {

struct TaskSpaceMinor {
  std::vector<int> rows;  // twist rows kept, ascending (0..5 = vx vy vz wx wy wz)
  double det = 0;
  bool singular = false;  // |det| below the relative tolerance
};

struct SingularityReport {
  int rank = 0;
  bool singular = false;           // rank < min(6, n)
  std::vector<TaskSpaceMinor> minors;  // all C(6, n) for n <= 6; empty for n > 6
  double det_weighted = 0;         // det(J^T S^2 J) computed by Binet-Cauchy (n <= 6)
  double sigma_min = 0, sigma_max = 0;
};

/// Relative tolerance: a singular value (or a minor) counts as zero below tolerance times the
/// scale of J (largest singular value; for minors its n-th power).
inline constexpr double kSingularTolerance = 1e-9;

/// `J` is 6 x n; `S` holds the six scaling weights xi_i (all 1 when empty).
SingularityReport AnalyzeSingularity(const Eigen::MatrixXd& J, const Eigen::VectorXd& S = {},
                                     double tolerance = kSingularTolerance);

/// All k-subsets of {0..n-1} in lexicographic order.
std::vector<std::vector<int>> Combinations(int n, int k);

}  // namespace cairn::geometry
