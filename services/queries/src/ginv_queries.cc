// The ginv handler: Moore-Penrose or weighted generalized inverse (Doty 1B/1, 2B/1).
#include <cassert>
#include <cmath>

#include "cairn/geometry/generalized_inverse.h"
#include "cairn/services/ginv_queries.h"

namespace cairn::services {

// A non-empty finite matrix and metrics that fit it (symmetric positive definite).
Status Validate(const GinvRequestMsg& r, const QueryContext&) {
  const int m = static_cast<int>(r.matrix.rows()), n = static_cast<int>(r.matrix.cols());
  if (m == 0 || n == 0) return Error{"matrix is empty"};
  if (!r.matrix.allFinite()) return Error{"matrix is not finite"};
  if (r.metric_domain) CAIRN_RETURN_IF_ERROR(geometry::ValidateMetric(*r.metric_domain, n, "metric_domain"));
  if (r.metric_range) CAIRN_RETURN_IF_ERROR(geometry::ValidateMetric(*r.metric_range, m, "metric_range"));
  return Status();
}

GinvReplyMsg HandleGinv(const GinvRequestMsg& r) {
  GinvReplyMsg out;
  out.id = r.id;
  const int m = static_cast<int>(r.matrix.rows()), n = static_cast<int>(r.matrix.cols());
  assert(m > 0 && n > 0 && "Validate(GinvRequestMsg) runs first (Answer<Q>)");
  const Eigen::MatrixXd Mq = r.metric_domain.value_or(Eigen::MatrixXd::Identity(n, n));
  const Eigen::MatrixXd Mv = r.metric_range.value_or(Eigen::MatrixXd::Identity(m, m));
  const bool weighted = r.metric_domain || r.metric_range;
  const auto g = weighted ? geometry::WeightedInverse(r.matrix, Mq, Mv) : geometry::PseudoInverse(r.matrix);
  out.inverse = g.inverse;
  out.rank = g.rank;
  out.status = QueryStatus::kOk;
  out.message = std::string(weighted ? "weighted generalized inverse" : "Moore-Penrose pseudo-inverse") +
                ", rank " + std::to_string(g.rank) + " (relative pivot tolerance 1e-10)";
  return out;
}

}  // namespace cairn::services
