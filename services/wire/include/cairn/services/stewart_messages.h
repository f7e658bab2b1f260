#pragma once
// Plain C++ forms of the Stewart-platform queries (proto/cairn.idl: StewartCheck*, StewartFk*).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cairn/geometry/stewart.h"
#include "cairn/geometry/stewart_calibration.h"
#include "cairn/geometry/stewart_workspace.h"
#include "cairn/services/fields.h"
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

struct StewartCheckReplyMsg : ReplyHeader {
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

struct StewartFkReplyMsg : ReplyHeader {
  std::vector<geometry::ForwardSolution> poses;
};

struct StewartCalibrateRequestMsg {
  std::string id;
  StewartPlatformMsg platform;  // nominal model
  std::vector<geometry::PoseMeasurement> measurements;
  std::string method = "leg_residual";  // or "perturbation" (the paper's scheme)
  int max_iterations = 20;
};

struct StewartCalibrateReplyMsg : ReplyHeader {
  geometry::CalibrationParams params;
  int iterations = 0;
  bool converged = false;
  std::vector<double> rms_history;
  int forward_solves = 0;
};

/// An axis-aligned box of plate positions (namespace scope, not nested: clang does not let
/// std::optional default-construct a nested struct with member initialisers of its own).
struct StewartBoxMsg {
  Eigen::Vector3d min = Eigen::Vector3d::Zero(), max = Eigen::Vector3d::Zero();
};

struct StewartWorkspaceRequestMsg {
  std::string id;
  StewartPlatformMsg platform;
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
  double resolution = 0.05;
  std::optional<StewartBoxMsg> box;  // default: DefaultWorkspaceBox
  std::optional<Eigen::Vector3d> orientation_at;  // also report the orientation range here
};

struct StewartWorkspaceReplyMsg : ReplyHeader {
  geometry::WorkspaceGrid grid;
  std::optional<geometry::OrientationRange> orientation_range;
};

// Field declarations (fields.h). StewartPlatformMsg (a preset name or a layout) and the JSON
// form of a trajectory (poses, or from/to/duration with accel_time defaulting to a quarter of
// it) are hand-written: detail/json_custom.h, detail/idl_conversions.h.

/// JSON {"position": [...], "rpy": [...]} (rpy defaults to 0); IDL Pose6.
CAIRN_FIELDS(geometry::PlatformPose) {
  CAIRN_FIELD_AT(position, p_BP, Required());
  CAIRN_FIELD(rpy);
}
/// IDL StewartTrajectory (its JSON form is hand-written).
CAIRN_FIELDS(geometry::PlatformTrajectory) {
  CAIRN_FIELD(from);
  CAIRN_FIELD(to);
  CAIRN_FIELD(duration);
  CAIRN_FIELD(accel_time);
  CAIRN_FIELD(period);
  CAIRN_FIELD(poses);
}
CAIRN_FIELDS(geometry::ConstraintViolation) {
  CAIRN_FIELD(constraint);
  CAIRN_FIELD(legs);
  CAIRN_FIELD(margin);
  CAIRN_FIELD(time);
}
/// JSON {"position", "rpy", "residual"}; IDL StewartFkSolution {pose, residual}.
CAIRN_FIELDS(geometry::ForwardSolution) {
  CAIRN_FIELD(pose, JsonFlat());
  CAIRN_FIELD(residual);
}
/// JSON {"pose", "leg_lengths"}; IDL PoseMeasurement.
CAIRN_FIELDS(geometry::PoseMeasurement) {
  CAIRN_FIELD(pose, Required());
  CAIRN_FIELD_AT(leg_lengths, readings, Required());
}
CAIRN_FIELDS(geometry::CalibrationParams) {
  CAIRN_FIELD_AT(base, b);
  CAIRN_FIELD_AT(plate, p);
  CAIRN_FIELD_AT(offsets, offset);
}

CAIRN_FIELDS(StewartCheckRequestMsg) {
  CAIRN_FIELD(id);
  CAIRN_FIELD(platform, Required());
  CAIRN_FIELD_IDL_PRESENT_IF(pose, !m.has_trajectory());
  CAIRN_FIELD(trajectory);
}
CAIRN_FIELDS(StewartCheckReplyMsg) {
  CAIRN_REPLY_HEADER_FIELDS();
  CAIRN_FIELD(feasible, Always());
  CAIRN_FIELD(leg_lengths, Always());
  CAIRN_FIELD(violations, Always());
  CAIRN_FIELD(samples, Always());
}
CAIRN_FIELDS(StewartFkRequestMsg) {
  CAIRN_FIELD(id);
  CAIRN_FIELD(platform, Required());
  CAIRN_FIELD(leg_lengths, Required() | MaxSize(6));
  CAIRN_FIELD(initial_pose);
  CAIRN_FIELD(all);
}
CAIRN_FIELDS(StewartFkReplyMsg) {
  CAIRN_REPLY_HEADER_FIELDS();
  CAIRN_FIELD(poses, Always());
}
CAIRN_FIELDS(StewartCalibrateRequestMsg) {
  CAIRN_FIELD(id);
  CAIRN_FIELD(platform, Required());
  CAIRN_FIELD(measurements, Required());
  CAIRN_FIELD(method, DefaultWhenZero());
  CAIRN_FIELD(max_iterations, Range(0, 1000) | DefaultWhenNonPositive());
}
CAIRN_FIELDS(StewartCalibrateReplyMsg) {
  CAIRN_REPLY_HEADER_FIELDS();
  CAIRN_FIELD_FLAT(params);
  CAIRN_FIELD(iterations, Always());
  CAIRN_FIELD(converged, Always());
  CAIRN_FIELD(rms_history, Always());
  CAIRN_FIELD(forward_solves, Always());
}

CAIRN_NAMED_JSON_CODECS(StewartCheck)
CAIRN_NAMED_JSON_CODECS(StewartFk)
CAIRN_NAMED_JSON_CODECS(StewartCalibrate)

// The workspace query's JSON nests what its IDL flattens (box, cells, orientation_range): its
// codecs stay hand-written.
/// JSON {"min": [x, y, z], "max": [x, y, z]}; IDL: the request's box_min and box_max, present
/// when has_box.
CAIRN_FIELDS(StewartBoxMsg) {
  CAIRN_FIELD_IDL(min, min, box_min, Required());
  CAIRN_FIELD_IDL(max, max, box_max, Required());
}
CAIRN_FIELDS(StewartWorkspaceRequestMsg) {
  CAIRN_FIELD(id);
  CAIRN_FIELD(platform, Required());
  CAIRN_FIELD(rpy);
  CAIRN_FIELD(resolution);
  CAIRN_FIELD_IDL_FLAT_IF(box, box, has_box);
  CAIRN_FIELD(orientation_at);
}
inline Status ParseStewartWorkspaceRequest(std::string_view json, StewartWorkspaceRequestMsg* out) {
  return ParseRequestFields(json, out);
}
std::string StewartWorkspaceReplyToJson(const StewartWorkspaceReplyMsg& reply);
/// Error reply for a document that could not be parsed.
std::string QueryErrorToJson(const std::string& id, const std::string& message);

}  // namespace cairn::services
