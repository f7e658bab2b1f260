#include "cairn/geometry/singularity.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>

namespace cairn::geometry {

std::vector<std::vector<int>> Combinations(int n, int k) {
  std::vector<std::vector<int>> out;
  if (k < 0 || k > n) return out;
  std::vector<int> c(k);
  for (int i = 0; i < k; ++i) c[i] = i;
  while (true) {
    out.push_back(c);
    int i = k - 1;
    while (i >= 0 && c[i] == n - k + i) --i;
    if (i < 0) break;
    ++c[i];
    for (int j = i + 1; j < k; ++j) c[j] = c[j - 1] + 1;
  }
  return out;
}

SingularityReport AnalyzeSingularity(const Eigen::MatrixXd& J, const Eigen::VectorXd& S_in, double tol) {
  SingularityReport r;
  const int n = static_cast<int>(J.cols());
  const Eigen::VectorXd S = S_in.size() == 6 ? S_in : Eigen::VectorXd::Ones(6);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
  const auto& sv = svd.singularValues();
  r.sigma_max = sv.size() ? sv[0] : 0;
  r.sigma_min = sv.size() ? sv[sv.size() - 1] : 0;
  for (int i = 0; i < sv.size(); ++i)
    if (sv[i] > tol * std::max(r.sigma_max, 1e-300)) ++r.rank;
  r.singular = r.rank < std::min(6, n);
  if (n > 6) return r;
  const double minor_scale = std::pow(std::max(r.sigma_max, 1e-300), n);
  for (const auto& rows : Combinations(6, n)) {
    Eigen::MatrixXd Jr(n, n);
    double weight = 1;
    for (int i = 0; i < n; ++i) {
      Jr.row(i) = J.row(rows[i]);
      weight *= S[rows[i]] * S[rows[i]];
    }
    TaskSpaceMinor m;
    m.rows = rows;
    m.det = Jr.determinant();
    m.singular = std::abs(m.det) <= tol * minor_scale;
    r.det_weighted += m.det * m.det * weight;
    r.minors.push_back(m);
  }
  return r;
}

}  // namespace cairn::geometry
