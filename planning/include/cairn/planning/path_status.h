#pragma once
// Outcomes of a path query, returned as values (OMPL's PlannerStatus habit): an expected failure
// such as an unreachable goal is a status, never an exception.
#include <optional>
#include <string>
#include <string_view>

namespace cairn::planning {

enum class PathStatus {
  kOk = 0,
  kInvalidRequest = 1,
  kStartInCollision = 2,
  kGoalInCollision = 3,
  kNoPath = 4,
  kTimeout = 7,  // the request's deadline passed (services' QueryStatus numbering)
};

/// Wire names: "OK", "INVALID_REQUEST", "START_IN_COLLISION", "GOAL_IN_COLLISION", "NO_PATH", "TIMEOUT".
std::string_view ToString(PathStatus status);
std::optional<PathStatus> PathStatusFromString(std::string_view name);

}  // namespace cairn::planning
