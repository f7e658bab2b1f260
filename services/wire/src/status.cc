#include "cairn/services/status.h"

#include <iterator>

namespace cairn::services {

namespace {
// The wire names in enum order (proto::QueryStatus has the same order).
constexpr std::string_view kStatusNames[] = {"OK",      "INVALID_REQUEST", "START_IN_COLLISION", "GOAL_IN_COLLISION",
                                             "NO_PATH", "NO_SOLUTION",     "INTERNAL_ERROR",     "TIMEOUT"};
constexpr int kStatusCount = static_cast<int>(std::size(kStatusNames));
static_assert(kStatusCount == static_cast<int>(QueryStatus::kTimeout) + 1, "a QueryStatus without a name");
}  // namespace

std::string_view ToString(QueryStatus status) {
  const int k = static_cast<int>(status);
  return k >= 0 && k < kStatusCount ? kStatusNames[k] : "INTERNAL_ERROR";
}

std::optional<QueryStatus> QueryStatusFromString(std::string_view name) {
  for (int k = 0; k < kStatusCount; ++k)
    if (kStatusNames[k] == name) return static_cast<QueryStatus>(k);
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
