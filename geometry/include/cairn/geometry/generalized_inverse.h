#pragma once
// Generalized inverses (Doty; Schwartz & Doty 1B/1, 2B/1): the Moore-Penrose pseudo-inverse and
// the weighted generalized inverse
//   J# = Mq^-1 C^T (C Mq^-1 C^T)^-1 (F^T Mv F)^-1 F^T Mv
// from a full-rank factorisation J = F C, which, unlike the pseudo-inverse, does not change with
// the units or frames of the domain (metric Mq) and range (metric Mv).
#include <Eigen/Core>
#include <optional>
#include <string>

#include "cairn/common/result.h"

namespace cairn::geometry {

struct GeneralizedInverseResult {
  Eigen::MatrixXd inverse;  // n x m for an m x n matrix
  int rank = 0;
};

/// Relative rank tolerance of the column-pivoted QR used for the factorisation: a pivot counts if
/// |R_kk| > tolerance * |R_00|.
inline constexpr double kDefaultRankTolerance = 1e-10;

/// Checks that M is a finite, symmetric (to 1e-9 relative), positive-definite `size` x `size`
/// matrix; returns a message naming it otherwise.
Status ValidateMetric(const Eigen::MatrixXd& M, int size, const std::string& name);

GeneralizedInverseResult PseudoInverse(const Eigen::MatrixXd& J,
                                       double tolerance = kDefaultRankTolerance);

/// Metrics: `metric_domain` (n x n) on the input space of J, `metric_range` (m x m) on its output
/// space. Inputs must be valid (see ValidateMetric); J must be finite.
GeneralizedInverseResult WeightedInverse(const Eigen::MatrixXd& J, const Eigen::MatrixXd& metric_domain,
                                         const Eigen::MatrixXd& metric_range,
                                         double tolerance = kDefaultRankTolerance);

}  // namespace cairn::geometry
