#pragma once
// Plain C++ forms of the Stewart-platform queries (proto/cairn.idl: StewartCheck*, StewartFk*).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cairn/geometry/stewart.h"
#include "cairn/geometry/stewart_calibration.h"
#include "cairn/geometry/stewart_workspace.h"
#include "cairn/services/status.h"

namespace cairn::services {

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

struct StewartCalibrateRequestMsg {
  std::string id;
  StewartPlatformMsg platform;  // nominal model
  std::vector<geometry::PoseMeasurement> measurements;
  std::string method = "leg_residual";  // or "perturbation" (the paper's scheme)
  int max_iterations = 20;
};

struct StewartCalibrateReplyMsg {
  std::string id;
  QueryStatus status = QueryStatus::kInvalidRequest;
  std::string message;
  geometry::CalibrationParams params;
  int iterations = 0;
  bool converged = false;
  std::vector<double> rms_history;
  int forward_solves = 0;
};

struct StewartWorkspaceRequestMsg {
  std::string id;
  StewartPlatformMsg platform;
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
  double resolution = 0.05;
  std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> box;  // default: DefaultWorkspaceBox
  std::optional<Eigen::Vector3d> orientation_at;  // also report the orientation range here
};

struct StewartWorkspaceReplyMsg {
  std::string id;
  QueryStatus status = QueryStatus::kInvalidRequest;
  std::string message;
  geometry::WorkspaceGrid grid;
  std::optional<geometry::OrientationRange> orientation_range;
};

// JSON forms (docs/queries.md). Parse failures set `error` and keep the id when present.
bool ParseStewartCheckRequest(std::string_view json, StewartCheckRequestMsg* out, std::string* error);
bool ParseStewartFkRequest(std::string_view json, StewartFkRequestMsg* out, std::string* error);
bool ParseStewartCalibrateRequest(std::string_view json, StewartCalibrateRequestMsg* out,
                                  std::string* error);
bool ParseStewartWorkspaceRequest(std::string_view json, StewartWorkspaceRequestMsg* out,
                                  std::string* error);
std::string StewartCheckReplyToJson(const StewartCheckReplyMsg& reply);
std::string StewartCalibrateReplyToJson(const StewartCalibrateReplyMsg& reply);
std::string StewartWorkspaceReplyToJson(const StewartWorkspaceReplyMsg& reply);
std::string StewartFkReplyToJson(const StewartFkReplyMsg& reply);
/// Error reply for a document that could not be parsed.
std::string QueryErrorToJson(const std::string& id, const std::string& message);

}  // namespace cairn::services
