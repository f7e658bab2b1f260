#pragma once
// Plain C++ forms of the wire messages in proto/cairn.idl, shared by the DDS service and the
// embedded CLI so both answer through the same handler.
#include <optional>
#include <string_view>
#include <string>
#include <vector>

#include "cairn/geometry/polygon.h"
#include "cairn/planning/path_planner.h"
#include "cairn/planning/moving_obstacles.h"
#include "cairn/services/fields.h"
#include "cairn/services/status.h"

namespace cairn::services {

/// A moving obstacle as path and arm queries carry it (planning/moving_obstacles.h).
using MovingObstacleMsg = planning::MovingObstacle;
using planning::FootprintPolygons;
using planning::PredictMovingObstacle;
using planning::ValidateMovingObstacle;

struct PathRequestMsg {
  std::string id;
  planning::PathQuery query;
  /// nullopt: plan among the world's crater set.
  std::optional<std::vector<geometry::Ring>> craters;
  /// Moving obstacles to keep clear of: their predicted footprints over `moving_horizon` seconds
  /// are added to the craters for this query. `use_tracks`: also every track cairnd holds
  /// (footprint radius `track_radius`).
  std::vector<MovingObstacleMsg> moving_obstacles;
  bool use_tracks = false;
  double moving_horizon = 5.0;
  double track_radius = 0.5;
  /// `use_map`: the live map's obstacles join the craters — occupied voxels between `map_z_min`
  /// and `map_z_max` as convex footprints (perception/map_footprints.h). cairnd uses its world
  /// map; an embedded `cairn query` reads the map file named by `map`.
  bool use_map = false;
  double map_z_min = 0.15, map_z_max = 2.0;
  std::string map;
  /// Time allowed for the work [ms]; 0: the server's default (cairnd --deadline-ms, 10 s), or
  /// none embedded. Past it the reply is TIMEOUT.
  int deadline_ms = 0;
  /// "visibility_graph" (the exact planner of 2A/1) or an OMPL planner by name
  /// (planning/sampling_planner.h) on the same grown obstacles, with OMPL's `time_limit` [s],
  /// `seed` and optional `simplify`.
  std::string planner = "visibility_graph";
  double time_limit = 1.0;
  unsigned seed = 1;
  bool simplify = false;
  /// "R2", or "dubins" / "reeds_shepp" with `turning_radius` [m] and the headings `start_yaw`,
  /// `goal_yaw` [rad] (OMPL planners only): curvature-limited paths, returned as dense polylines
  /// of the curve; the obstacles are grown by robot_radius + 0.04 m so the curve keeps the radius.
  std::string state_space = "R2";
  double turning_radius = 0;
  double start_yaw = 0, goal_yaw = 0;
};

struct PathReplyMsg : ReplyHeader {
  std::vector<geometry::Vec2> path;
  double length = 0.0;
  std::string planner;         // the planner that answered
  double planning_time = 0.0;  // OMPL planners: seconds spent [s] (0 for the visibility graph)
};

/// IDL Point2; JSON `[x, y]` (detail/json_custom.h).
CAIRN_FIELDS(geometry::Vec2) {
  CAIRN_FIELD(x);
  CAIRN_FIELD(y);
}

// Craters (JSON: arrays of [x, y]; errors name "crater i vertex k") and moving obstacles (IDL:
// flat x, y, z, vx, ...) have hand-written forms: detail/json_custom.h, detail/idl_conversions.h.
CAIRN_FIELDS(PathRequestMsg) {
  CAIRN_FIELD(id);
  CAIRN_FIELD_AT(start, query.start, Required());
  CAIRN_FIELD_AT(goal, query.goal, Required());
  CAIRN_FIELD_AT(robot_radius, query.robot_radius, Required());
  CAIRN_FIELD_AT(chord_tolerance, query.chord_tolerance, DefaultWhenZero());
  // docs/queries.md's work limits: 10,000 craters, 200,000 vertices (in all: ValidateCraters).
  CAIRN_FIELD(craters, MaxSize(10000) | ElementMaxSize(200000));
  CAIRN_FIELD(moving_obstacles, MaxSize(10000));
  CAIRN_FIELD(use_tracks);
  CAIRN_FIELD(moving_horizon, DefaultWhenNonPositive());
  CAIRN_FIELD(track_radius, DefaultWhenNonPositive());
  CAIRN_FIELD(use_map);
  // Both 0 on the wire: not set. Anything else is validated as given.
  CAIRN_FIELD_IDL_PRESENT_IF(map_z_min, m.map_z_min() != 0.0 || m.map_z_max() != 0.0);
  CAIRN_FIELD_IDL_PRESENT_IF(map_z_max, m.map_z_min() != 0.0 || m.map_z_max() != 0.0);
  CAIRN_FIELD_JSON_ONLY(map, OmitEmpty() | Explain("a file name"));
  CAIRN_FIELD(deadline_ms, Range(1, kMaxDeadlineMs) | DefaultWhenNonPositive() | WrittenIf(self.deadline_ms > 0) |
                               Explain("a whole number of milliseconds in [1, 3600000]"));
  CAIRN_FIELD(planner, DefaultWhenZero() | Explain("a planner name"));
  CAIRN_FIELD(time_limit, DefaultWhenNonPositive() | Explain("a number of seconds"));
  CAIRN_FIELD(seed, Range(1, 4294967295.0) | DefaultWhenZero() | Explain("a whole number in [1, 4294967295]"));
  CAIRN_FIELD(simplify);
  CAIRN_FIELD(state_space, DefaultWhenZero() | Explain("\"R2\", \"dubins\" or \"reeds_shepp\""));
  CAIRN_FIELD(turning_radius);
  CAIRN_FIELD(start_yaw);
  CAIRN_FIELD(goal_yaw);
}

CAIRN_FIELDS(PathReplyMsg) {
  CAIRN_REPLY_HEADER_FIELDS();
  CAIRN_FIELD(path, Always());
  CAIRN_FIELD(length, Always());
  CAIRN_FIELD(planner, Always() | OmitEmpty());
  CAIRN_FIELD(planning_time, Always() | WrittenIf(self.planning_time > 0));
}

/// Parses a path request; an Error says what is wrong. `out->id` is filled
/// whenever the document has a string id, so the error reply can still echo it.
inline Status ParsePathRequest(std::string_view json_text, PathRequestMsg* out) {
  return ParseRequestFields(json_text, out);
}
inline std::string PathRequestToJson(const PathRequestMsg& request) { return RequestFieldsToJson(request, "path"); }
inline std::string PathReplyToJson(const PathReplyMsg& reply, int indent = 2) {
  return ReplyFieldsToJson(reply, indent);
}

}  // namespace cairn::services
