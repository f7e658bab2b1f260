#include <cmath>
#include <nlohmann/json.hpp>

#include "cairn/geometry/generalized_inverse.h"
#include "cairn/services/ginv_messages.h"
#include "detail/json_request.h"

namespace cairn::services {
namespace {

using nlohmann::json;

using Bad = detail::JsonError;

Eigen::MatrixXd Matrix(const json& j, const std::string& what) { return detail::RequireMatrix(j, what); }

}  // namespace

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
  if (auto e = geometry::ValidateMetric(Mq, n, "metric_domain")) {
    out.message = *e;
    return out;
  }
  if (auto e = geometry::ValidateMetric(Mv, m, "metric_range")) {
    out.message = *e;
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

bool ParseGinvRequest(std::string_view text, GinvRequestMsg* out, std::string* error) {
  *out = {};
  return detail::ParseRequestObject(text, &out->id, error, [&](const json& j) {
    detail::CheckKeys(j, {"type", "id", "matrix", "metric_domain", "metric_range"});
    out->matrix = Matrix(detail::RequireField(j, "matrix"), "matrix");
    if (j.contains("metric_domain")) out->metric_domain = Matrix(j["metric_domain"], "metric_domain");
    if (j.contains("metric_range")) out->metric_range = Matrix(j["metric_range"], "metric_range");
  });
}

std::string GinvReplyToJson(const GinvReplyMsg& r) {
  json j = {{"id", r.id}, {"status", std::string(ToString(r.status))}, {"message", r.message}};
  if (r.status == QueryStatus::kOk) {
    j["rank"] = r.rank;
    j["inverse"] = detail::ToJson(r.inverse);
  }
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace cairn::services
