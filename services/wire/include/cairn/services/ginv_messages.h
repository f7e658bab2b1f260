#pragma once
// `ginv` query: Moore-Penrose or weighted generalized inverse (Doty 1B/1, 2B/1).
#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>

#include "cairn/services/stewart_messages.h"  // QueryStatus

namespace cairn::services {

struct GinvRequestMsg {
  std::string id;
  Eigen::MatrixXd matrix;
  std::optional<Eigen::MatrixXd> metric_domain, metric_range;  // identity when absent
};

struct GinvReplyMsg {
  std::string id;
  QueryStatus status = QueryStatus::kInvalidRequest;
  std::string message;
  Eigen::MatrixXd inverse;
  int rank = 0;
};

bool ParseGinvRequest(std::string_view json, GinvRequestMsg* out, std::string* error);
std::string GinvReplyToJson(const GinvReplyMsg& reply);

}  // namespace cairn::services
