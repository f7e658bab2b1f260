#include "cairn/planning/path_status.h"

namespace cairn::planning {

std::string_view ToString(PathStatus status) {
  switch (status) {
    case PathStatus::kOk: return "OK";
    case PathStatus::kInvalidRequest: return "INVALID_REQUEST";
    case PathStatus::kStartInCollision: return "START_IN_COLLISION";
    case PathStatus::kGoalInCollision: return "GOAL_IN_COLLISION";
    case PathStatus::kNoPath: return "NO_PATH";
    case PathStatus::kTimeout: return "TIMEOUT";
  }
  return "INVALID_REQUEST";
}

std::optional<PathStatus> PathStatusFromString(std::string_view name) {
  for (PathStatus s : {PathStatus::kOk, PathStatus::kInvalidRequest, PathStatus::kStartInCollision,
                       PathStatus::kGoalInCollision, PathStatus::kNoPath, PathStatus::kTimeout}) {
    if (ToString(s) == name) return s;
  }
  return std::nullopt;
}

}  // namespace cairn::planning
