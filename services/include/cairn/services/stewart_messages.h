#pragma once
// Plain C++ forms of the Stewart-platform queries (proto/cairn.idl: StewartCheck*, StewartFk*).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cairn/geometry/stewart.h"

namespace cairn::services {

/// Status of the non-path queries (OMPL-style outcome values).
enum class QueryStatus { kOk = 0, kInvalidRequest = 1, kNoSolution = 2 };
/// "OK", "INVALID_REQUEST", "NO_SOLUTION".
std::string_view ToString(QueryStatus status);
std::optional<QueryStatus> QueryStatusFromString(std::string_view name);

struct StewartPlatformMsg {
  std::string preset;  // non-empty: the platform came from this preset
  geometry::StewartPlatform platform;
};

struct StewartCheckRequestMsg {
  std::string id;
  StewartPlatformMsg platform;
  std::optional<geometry::PlatformPose> pose;
  std::optional<geometry::PlatformTrajectory> trajectory;
};

struct StewartCheckReplyMsg {
  std::string id;
  QueryStatus status = QueryStatus::kInvalidRequest;
  std::string message;
  bool feasible = false;
  std::vector<double> leg_lengths;
  std::vector<geometry::ConstraintViolation> violations;
  int samples = 0;
};

struct StewartFkRequestMsg {
  std::string id;
  StewartPlatformMsg platform;
  std::vector<double> leg_lengths;
  std::optional<geometry::PlatformPose> initial_pose;
  bool all = false;
};

struct StewartFkReplyMsg {
  std::string id;
  QueryStatus status = QueryStatus::kInvalidRequest;
  std::string message;
  std::vector<geometry::ForwardSolution> poses;
};

StewartCheckReplyMsg HandleStewartCheck(const StewartCheckRequestMsg& request);
StewartFkReplyMsg HandleStewartFk(const StewartFkRequestMsg& request);

// JSON forms (docs/queries.md). Parse failures set `error` and keep the id when present.
bool ParseStewartCheckRequest(std::string_view json, StewartCheckRequestMsg* out, std::string* error);
bool ParseStewartFkRequest(std::string_view json, StewartFkRequestMsg* out, std::string* error);
std::string StewartCheckReplyToJson(const StewartCheckReplyMsg& reply);
std::string StewartFkReplyToJson(const StewartFkReplyMsg& reply);
/// Error reply for a document that could not be parsed.
std::string QueryErrorToJson(const std::string& id, const std::string& message);

}  // namespace cairn::services
