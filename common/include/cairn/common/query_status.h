#pragma once
// The one outcome vocabulary of every query and planner (OMPL's PlannerStatus habit): an expected
// failure is a status value, never an exception. It lives here, below every layer that produces
// one — geometry's solvers (NO_SOLUTION), the planners (the path statuses, TIMEOUT), the services
// (INTERNAL_ERROR) — so no layer numbers its statuses to match another's. The names are the wire
// names (JSON strings; the IDL enum proto::QueryStatus has the same order). Header-only.
#include <iterator>
#include <optional>
#include <string_view>

namespace cairn {

enum class QueryStatus {
  kOk = 0,
  kInvalidRequest = 1,
  kStartInCollision = 2,  // path
  kGoalInCollision = 3,   // path
  kNoPath = 4,            // path
  kNoSolution = 5,        // forward kinematics, identification, interception, ...
  kInternalError = 6,     // the handler failed (a bug or a library's exception); the reply still comes
  kTimeout = 7,           // the time budget or the request's deadline passed
};

namespace detail {
// The wire names in enum order.
inline constexpr std::string_view kQueryStatusNames[] = {
    "OK", "INVALID_REQUEST", "START_IN_COLLISION", "GOAL_IN_COLLISION",
    "NO_PATH", "NO_SOLUTION", "INTERNAL_ERROR", "TIMEOUT"};
inline constexpr int kQueryStatusCount = static_cast<int>(std::size(kQueryStatusNames));
static_assert(kQueryStatusCount == static_cast<int>(QueryStatus::kTimeout) + 1, "a QueryStatus without a name");
}  // namespace detail

/// "OK", "INVALID_REQUEST", "START_IN_COLLISION", "GOAL_IN_COLLISION", "NO_PATH", "NO_SOLUTION",
/// "INTERNAL_ERROR", "TIMEOUT".
inline std::string_view ToString(QueryStatus status) {
  const int k = static_cast<int>(status);
  return k >= 0 && k < detail::kQueryStatusCount ? detail::kQueryStatusNames[k] : "INTERNAL_ERROR";
}

inline std::optional<QueryStatus> QueryStatusFromString(std::string_view name) {
  for (int k = 0; k < detail::kQueryStatusCount; ++k)
    if (detail::kQueryStatusNames[k] == name) return static_cast<QueryStatus>(k);
  return std::nullopt;
}

}  // namespace cairn
