#include "cairn/services/status.h"

namespace cairn::services {

std::string_view ToString(QueryStatus status) {
  switch (status) {
    case QueryStatus::kOk: return "OK";
    case QueryStatus::kInvalidRequest: return "INVALID_REQUEST";
    case QueryStatus::kStartInCollision: return "START_IN_COLLISION";
    case QueryStatus::kGoalInCollision: return "GOAL_IN_COLLISION";
    case QueryStatus::kNoPath: return "NO_PATH";
    case QueryStatus::kNoSolution: return "NO_SOLUTION";
    case QueryStatus::kInternalError: return "INTERNAL_ERROR";
    case QueryStatus::kTimeout: return "TIMEOUT";
  }
  return "INTERNAL_ERROR";
}

std::optional<QueryStatus> QueryStatusFromString(std::string_view name) {
  for (int k = 0; k <= static_cast<int>(QueryStatus::kTimeout); ++k)
    if (ToString(static_cast<QueryStatus>(k)) == name) return static_cast<QueryStatus>(k);
  return std::nullopt;
}

QueryStatus FromPlanner(planning::PathStatus status) {
  switch (status) {
    case planning::PathStatus::kOk: return QueryStatus::kOk;
    case planning::PathStatus::kInvalidRequest: return QueryStatus::kInvalidRequest;
    case planning::PathStatus::kStartInCollision: return QueryStatus::kStartInCollision;
    case planning::PathStatus::kGoalInCollision: return QueryStatus::kGoalInCollision;
    case planning::PathStatus::kNoPath: return QueryStatus::kNoPath;
    case planning::PathStatus::kTimeout: return QueryStatus::kTimeout;
  }
  return QueryStatus::kInternalError;
}

}  // namespace cairn::services
