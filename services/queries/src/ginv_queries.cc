// The ginv handler: Moore-Penrose or weighted generalized inverse (Doty 1B/1, 2B/1).
#include <cmath>

#include "cairn/geometry/generalized_inverse.h"
#include "cairn/services/ginv_queries.h"

namespace cairn::services {

GinvReplyMsg HandleGinv(const GinvRequestMsg& r) {
  GinvReplyMsg out;
  out.id = r.id;
  const int m = static_cast<int>(r.matrix.rows()), n = static_cast<int>(r.matrix.cols());
  if (m == 0 || n == 0) {
    out.message = "matrix is empty";
    return out;
  }
  if (!r.matrix.allFinite()) {
    out.message = "matrix is not finite";
    return out;
  }
  const Eigen::MatrixXd Mq = r.metric_domain.value_or(Eigen::MatrixXd::Identity(n, n));
  const Eigen::MatrixXd Mv = r.metric_range.value_or(Eigen::MatrixXd::Identity(m, m));
  if (Status e = geometry::ValidateMetric(Mq, n, "metric_domain"); !e.ok()) {
    out.message = e.message();
    return out;
  }
  if (Status e = geometry::ValidateMetric(Mv, m, "metric_range"); !e.ok()) {
    out.message = e.message();
    return out;
  }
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
