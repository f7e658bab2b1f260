#pragma once
// The replies' common header and the services' use of the one outcome vocabulary (QueryStatus,
// common/query_status.h, shared with the planners).
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

#include "cairn/common/result.h"
#include "cairn/common/query_status.h"

namespace cairn::services {

using ::cairn::QueryStatus;
using ::cairn::QueryStatusFromString;
using ::cairn::ToString;

/// Largest `deadline_ms` a request may give (one hour).
inline constexpr int kMaxDeadlineMs = 3600 * 1000;

/// The three members every reply starts with, in this order (CAIRN_REPLY_HEADER_FIELDS declares
/// them; the IDL replies start with the same three).
struct ReplyHeader {
  std::string id;
  QueryStatus status = QueryStatus::kInvalidRequest;
  std::string message;
};

using ::cairn::Error;
using ::cairn::Result;
using ::cairn::Status;

}  // namespace cairn::services

