#pragma once
// Plain C++ forms of the wire messages in proto/cairn.idl, shared by the DDS service and the
// embedded CLI so both answer through the same handler.
#include <optional>
#include <string>
#include <vector>

#include "cairn/geometry/polygon.h"
#include "cairn/planning/path_planner.h"

namespace cairn::services {

struct PathRequestMsg {
  std::string id;
  planning::PathQuery query;
  /// nullopt: plan among the world's crater set.
  std::optional<std::vector<geometry::Ring>> craters;
};

struct PathReplyMsg {
  std::string id;
  planning::PathStatus status = planning::PathStatus::kInvalidRequest;
  std::string message;
  std::vector<geometry::Vec2> path;
  double length = 0.0;
};

}  // namespace cairn::services
