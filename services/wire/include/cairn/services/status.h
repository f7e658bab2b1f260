#pragma once
// One outcome vocabulary for every query (OMPL's PlannerStatus habit): an expected failure is a
// status in the reply, never an exception. The names are the wire names (JSON strings, IDL enum
// proto::QueryStatus in the same order); the path statuses keep the names they always had.
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

#include "cairn/common/result.h"
#include "cairn/planning/path_status.h"

namespace cairn::services {

enum class QueryStatus {
  kOk = 0,
  kInvalidRequest = 1,
  kStartInCollision = 2,  // path
  kGoalInCollision = 3,   // path
  kNoPath = 4,            // path
  kNoSolution = 5,        // forward kinematics, identification, interception, ...
  kInternalError = 6,     // the handler failed (a bug or a library's exception); the reply still comes
  kTimeout = 7,           // the request's deadline passed
};

/// "OK", "INVALID_REQUEST", "START_IN_COLLISION", "GOAL_IN_COLLISION", "NO_PATH", "NO_SOLUTION",
/// "INTERNAL_ERROR", "TIMEOUT".
std::string_view ToString(QueryStatus status);
std::optional<QueryStatus> QueryStatusFromString(std::string_view name);
/// Largest `deadline_ms` a request may give (one hour).
inline constexpr int kMaxDeadlineMs = 3600 * 1000;

/// The planner's outcome under its wire name.
QueryStatus FromPlanner(planning::PathStatus status);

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

