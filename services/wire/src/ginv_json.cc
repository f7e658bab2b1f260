// JSON form of the ginv query (docs/queries.md).
#include <cmath>
#include <nlohmann/json.hpp>

#include "cairn/services/ginv_messages.h"
#include "detail/json_request.h"

namespace cairn::services {
namespace {

using nlohmann::json;

using Bad = detail::JsonError;

Eigen::MatrixXd Matrix(const json& j, const std::string& what) { return detail::RequireMatrix(j, what); }

}  // namespace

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
