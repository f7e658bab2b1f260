#pragma once
// `ginv` query: Moore-Penrose or weighted generalized inverse (Doty 1B/1, 2B/1).
#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>

#include "cairn/services/fields.h"
#include "cairn/services/stewart_messages.h"  // QueryStatus

namespace cairn::services {

struct GinvRequestMsg {
  std::string id;
  Eigen::MatrixXd matrix;
  std::optional<Eigen::MatrixXd> metric_domain, metric_range;  // identity when absent
};

struct GinvReplyMsg : ReplyHeader {
  Eigen::MatrixXd inverse;
  int rank = 0;
};

CAIRN_FIELDS(GinvRequestMsg) {
  CAIRN_FIELD(id);
  CAIRN_FIELD(matrix, Required());
  CAIRN_FIELD(metric_domain);
  CAIRN_FIELD(metric_range);
}

CAIRN_FIELDS(GinvReplyMsg) {
  CAIRN_REPLY_HEADER_FIELDS();
  CAIRN_FIELD(inverse);
  CAIRN_FIELD(rank);
}

CAIRN_NAMED_JSON_CODECS(Ginv)

}  // namespace cairn::services
