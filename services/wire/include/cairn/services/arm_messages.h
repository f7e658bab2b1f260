#pragma once
// Plain C++ forms of the arm queries (proto/cairn.idl: StateTransfer*, NullSpaceStep*,
// Singularity*, WorkspaceMap*): Doty 1B/1 and 2B/1, Wegerif et al. 1D/1, Zhuang et al. 2B/2.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/geometry/manipulability_map.h"
#include "cairn/geometry/serial_chain.h"
#include "cairn/geometry/symbolic_singularity.h"
#include "cairn/planning/arm_world.h"
#include "cairn/planning/null_space_avoidance.h"
#include "cairn/services/fields.h"
#include "cairn/services/path_messages.h"  // MovingObstacleMsg
#include "cairn/services/stewart_messages.h"  // QueryStatus

namespace cairn::services {

/// The `chain` object shared by every arm query: a DH table (numbers; names allowed in symbolic
/// singularity mode), optional limits and capsule radii, or a preset name.
struct ArmChainMsg {
  std::string preset;
  geometry::SerialChain chain;
  std::vector<geometry::SymbolicDhJoint> text;  // the same table as text (names kept)
  bool has_names = false;                        // some DH entry is a parameter name
};

struct StateTransferRequestMsg {
  std::string id;
  std::optional<Eigen::MatrixXd> A, B;    // continuous, with T > 0 ...
  double T = 0;
  std::optional<Eigen::MatrixXd> Ad, Bd;  // ... or already discrete
  Eigen::VectorXd x0, xf;
  int steps = 1;
  std::optional<Eigen::MatrixXd> metric_state, metric_input;
  std::string inverse = "weighted";  // "weighted" | "pseudo"
};

struct StateTransferReplyMsg : ReplyHeader {
  std::vector<Eigen::VectorXd> inputs;  // time order u(k0) .. u(k1-1)
  Eigen::MatrixXd Ad, Bd;
  int rank = 0;
  Eigen::VectorXd x_final;
};

struct NullSpaceStepRequestMsg {
  std::string id;
  ArmChainMsg chain;
  Eigen::VectorXd q;
  planning::TaskKind task = planning::TaskKind::kPosition;
  std::optional<Eigen::VectorXd> velocity;  // desired tool velocity (3 or 6, base frame) ...
  std::optional<Eigen::Vector3d> target;    // ... or a tool position to move toward
  double target_gain = 1.0;                 // 1/s: xe = gain * (target - p), capped at max_speed
  double max_speed = 0.25;                  // m/s
  std::vector<planning::ObstaclePoint> obstacles;
  std::vector<planning::SkinReading> skin;
  std::vector<planning::SphereObstacle> spheres;
  std::vector<planning::BoxObstacle> boxes;
  struct CraterColumn {
    std::vector<Eigen::Vector2d> polygon;
    double z_lo = -0.5, z_hi = 0;
  };
  std::vector<CraterColumn> craters;  // crater polygons as columns (foundation issue's craters)
  std::string octree;  // path to a .bt map; its occupied voxels are obstacles
  /// Moving obstacles as spheres at their predicted positions over `moving_horizon` seconds
  /// (every 0.1 s); `use_tracks` adds cairnd's tracks (radius `track_radius`).
  std::vector<MovingObstacleMsg> moving_obstacles;
  bool use_tracks = false;
  double moving_horizon = 0.5, track_radius = 0.1;
  planning::AvoidanceGains gains;
};

struct NullSpaceStepReplyMsg : ReplyHeader {
  Eigen::VectorXd joint_rates;
  int mode = 0;  // 1, 2, 3 as in 1D/1
  double task_residual = 0;
  double min_clearance = 0;  // inf when no obstacle was given
  int obstacles_used = 0;
};

struct SingularityRequestMsg {
  std::string id;
  ArmChainMsg chain;
  std::optional<Eigen::VectorXd> q;  // required unless symbolic
  std::optional<int> frame;          // default: the end frame n
  bool symbolic = false;
  std::optional<Eigen::VectorXd> weights;  // the six xi_i of S (default 1)
};

struct SingularityMinorMsg {
  std::vector<int> rows;
  double det = 0;
  bool singular = false;
  std::string expr;  // symbolic mode
};

struct SingularityReplyMsg : ReplyHeader {
  bool numeric = false;  // rank/singular/det fields valid
  int rank = 0;
  bool singular = false;
  double det_weighted = 0;
  std::vector<SingularityMinorMsg> minors;
  Eigen::MatrixXd jacobian;
  std::vector<std::vector<std::string>> jacobian_expr;  // symbolic mode
  std::string det_weighted_expr, surface;                // symbolic mode
};

struct WorkspaceMapRequestMsg {
  std::string id;
  std::optional<ArmChainMsg> chain;       // a chain ...
  std::optional<Eigen::Vector3d> laser_tracker_bi;  // ... or 2B/2's laser tracker with this b_i
  double laser_length = 1.0;              // l for the tracker
  int joint_i = 0, joint_j = 1;
  double lo_i = -M_PI, hi_i = M_PI, lo_j = -M_PI, hi_j = M_PI;
  int cells_i = 200, cells_j = 200;
  std::optional<Eigen::VectorXd> q;  // the joints not swept (default 0)
  geometry::DexterityMeasure measure = geometry::DexterityMeasure::kConditionNumber;
  std::vector<int> rows = {0, 1, 2};  // task rows for chains
};

struct WorkspaceMapReplyMsg : ReplyHeader {
  geometry::JointGridMap map;
};

/// `arm_fk`: the end frame's pose, its position and the base-frame Jacobian at the tool point;
/// with `all_frames`, the pose of every frame 1..n (MoveIt's GetPositionFK for a DH chain).
struct ArmFkRequestMsg {
  std::string id;
  ArmChainMsg chain;
  Eigen::VectorXd q;
  bool all_frames = false;
};

struct ArmFkReplyMsg : ReplyHeader {
  Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();  // X_0n
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // p_0n_0
  Eigen::MatrixXd jacobian;                            // 6 x n
  std::vector<Eigen::Matrix4d> frames;                 // X_0i, i = 1..n (all_frames)
};

/// `arm_plan`: a collision-free joint-space motion of a DH chain (issue "Planner benchmarks",
/// item 4; planning/arm_motion_planner.h): OMPL's planners, validity from the capsules against
/// spheres, crater columns, moving obstacles (swept over `moving_horizon`) and an OctoMap.
struct ArmPlanRequestMsg {
  std::string id;
  ArmChainMsg chain;
  Eigen::VectorXd q_start, q_goal;
  std::string planner = "RRTConnect";
  double time_limit = 1.0;  // [s]
  unsigned seed = 1;
  bool simplify = false;
  double clearance = 0;  // required capsule-to-obstacle clearance [m]
  std::vector<planning::SphereObstacle> spheres;
  std::vector<NullSpaceStepRequestMsg::CraterColumn> craters;
  std::vector<MovingObstacleMsg> moving_obstacles;
  bool use_tracks = false;
  double moving_horizon = 0.5, track_radius = 0.1;
  /// cairnd's live world map (sensor voxels and crater columns); embedded it needs `map`.
  bool use_map = false;
  /// A .bt / .ot map file: any path embedded, a plain name in the operator's --maps-dir in cairnd.
  std::string map;
  int deadline_ms = 0;
};

struct ArmPlanReplyMsg : ReplyHeader {
  Eigen::MatrixXd waypoints;  // one row per waypoint, q_start first, q_goal last
  double length = 0;          // joint-space length
  double min_clearance = 0;   // over the densely re-checked path [m] (Infinity: no obstacles)
  std::string planner;
  double planning_time = 0;   // [s]
  int checked_states = 0;
};

// ArmChainMsg's JSON form (a preset name or {"dh", "limits", "capsules"}) is hand-written
// (detail/json_custom.h), as is its IDL form (detail/idl_conversions.h).
CAIRN_FIELDS(ArmFkRequestMsg) {
  CAIRN_FIELD(id);
  CAIRN_FIELD(chain, Required());
  CAIRN_FIELD(q, Required() | MaxSize(64));
  CAIRN_FIELD(all_frames);
}
CAIRN_FIELDS(ArmFkReplyMsg) {
  CAIRN_REPLY_HEADER_FIELDS();
  CAIRN_FIELD(pose);
  CAIRN_FIELD(position);
  CAIRN_FIELD(jacobian);
  CAIRN_FIELD(frames, OmitEmpty());
}
CAIRN_NAMED_JSON_CODECS(ArmFk)

// The IDL forms of state_transfer's request and null_space_step, from their fields. Their JSON
// forms stay hand-written (arm_json.cc): alternatives (A, B, T or Ad, Bd) and nested obstacle
// objects whose keys differ from the members.
CAIRN_FIELDS(StateTransferRequestMsg) {
  CAIRN_FIELD(id);
  CAIRN_FIELD(A);
  CAIRN_FIELD(B);
  CAIRN_FIELD(T);
  CAIRN_FIELD(Ad);
  CAIRN_FIELD(Bd);
  CAIRN_FIELD(x0);
  CAIRN_FIELD(xf);
  CAIRN_FIELD(steps);
  CAIRN_FIELD(metric_state);
  CAIRN_FIELD(metric_input);
  CAIRN_FIELD(inverse, DefaultWhenZero());
}
CAIRN_JSON_HAND_WRITTEN(StateTransferRequestMsg);
/// Written for every status but INVALID_REQUEST: a NO_SOLUTION reply still shows the discrete
/// system and its rank. IDL: `inputs` is a DenseMatrix, one row per input.
CAIRN_FIELDS(StateTransferReplyMsg) {
  CAIRN_REPLY_HEADER_FIELDS();
  const bool shown = self.status != QueryStatus::kInvalidRequest;
  CAIRN_FIELD(inputs, Always() | WrittenIf(shown));
  CAIRN_FIELD(Ad, Always() | WrittenIf(shown));
  CAIRN_FIELD(Bd, Always() | WrittenIf(shown));
  CAIRN_FIELD(rank, Always() | WrittenIf(shown));
  CAIRN_FIELD(x_final, Always() | WrittenIf(shown));
}

CAIRN_FIELDS(planning::ObstaclePoint) {
  CAIRN_FIELD(link);
  CAIRN_FIELD_AT(point, p_0);
  CAIRN_FIELD_AT(obstacle, obstacle_0);
}
CAIRN_FIELDS(planning::SkinReading) {
  CAIRN_FIELD(link);
  CAIRN_FIELD_AT(position, p_L);
  CAIRN_FIELD_AT(normal, n_L);
  CAIRN_FIELD(range);
}
CAIRN_FIELDS(planning::SphereObstacle) {
  CAIRN_FIELD_AT(center, center_0);
  CAIRN_FIELD(radius);
}
CAIRN_FIELDS(NullSpaceStepRequestMsg::CraterColumn) {
  CAIRN_FIELD(polygon);
  CAIRN_FIELD(z_lo);
  CAIRN_FIELD(z_hi);
}
/// IDL: in the request itself; each <= 0 keeps the default.
CAIRN_FIELDS(planning::AvoidanceGains) {
  CAIRN_FIELD(sensing_range, DefaultWhenNonPositive());
  CAIRN_FIELD(threshold, DefaultWhenNonPositive());
  CAIRN_FIELD(avoid_speed, DefaultWhenNonPositive());
  CAIRN_FIELD(k_gain, DefaultWhenNonPositive());
}
CAIRN_FIELDS(NullSpaceStepRequestMsg) {
  CAIRN_FIELD(id);
  CAIRN_FIELD(chain);
  CAIRN_FIELD(q);
  CAIRN_FIELD(task);  // IDL: "position" | "pose"
  CAIRN_FIELD(velocity);
  CAIRN_FIELD(target);
  CAIRN_FIELD(target_gain, DefaultWhenNonPositive());
  CAIRN_FIELD(max_speed, DefaultWhenNonPositive());
  CAIRN_FIELD(obstacles);
  CAIRN_FIELD(skin);
  CAIRN_FIELD(spheres);
  CAIRN_FIELD(boxes);
  CAIRN_FIELD(craters);
  CAIRN_FIELD(octree);
  CAIRN_FIELD(moving_obstacles);
  CAIRN_FIELD(use_tracks);
  CAIRN_FIELD(moving_horizon);
  CAIRN_FIELD(track_radius, DefaultWhenNonPositive());
  CAIRN_FIELD_IDL_FLAT(gains, gains);
}
CAIRN_JSON_HAND_WRITTEN(NullSpaceStepRequestMsg);
CAIRN_FIELDS(NullSpaceStepReplyMsg) {
  CAIRN_REPLY_HEADER_FIELDS();
  CAIRN_FIELD(joint_rates);
  CAIRN_FIELD(mode);
  CAIRN_FIELD(task_residual);
  CAIRN_FIELD(min_clearance);
  CAIRN_FIELD(obstacles_used);
}

CAIRN_FIELDS(ArmPlanRequestMsg) {
  CAIRN_FIELD(id);
  CAIRN_FIELD(chain, Required());
  CAIRN_FIELD(q_start, Required() | MaxSize(64));
  CAIRN_FIELD(q_goal, Required() | MaxSize(64));
  CAIRN_FIELD(planner, DefaultWhenZero() | Explain("a planner name"));
  CAIRN_FIELD(time_limit, DefaultWhenNonPositive() | Explain("a number of seconds"));
  CAIRN_FIELD(seed, Range(1, 4294967295.0) | DefaultWhenZero() | Explain("a whole number in [1, 4294967295]"));
  CAIRN_FIELD(simplify);
  CAIRN_FIELD(clearance);
  CAIRN_FIELD(spheres, MaxSize(10000));
  CAIRN_FIELD(craters, MaxSize(10000));
  CAIRN_FIELD(moving_obstacles, MaxSize(10000));
  CAIRN_FIELD(use_tracks);
  CAIRN_FIELD(moving_horizon);
  CAIRN_FIELD(track_radius, DefaultWhenNonPositive());
  CAIRN_FIELD(use_map);
  CAIRN_FIELD_IDL(map, map, map_name, OmitEmpty() | Explain("a file name"));  // `map` is an IDL keyword
  CAIRN_FIELD(deadline_ms, Range(1, kMaxDeadlineMs) | DefaultWhenNonPositive() | WrittenIf(self.deadline_ms > 0) |
                               Explain("a whole number of milliseconds in [1, 3600000]"));
}
CAIRN_FIELDS(ArmPlanReplyMsg) {
  CAIRN_REPLY_HEADER_FIELDS();
  CAIRN_FIELD(waypoints, Always());
  CAIRN_FIELD(length, Always());
  CAIRN_FIELD(min_clearance);
  CAIRN_FIELD(planner, Always() | OmitEmpty());
  CAIRN_FIELD(planning_time, Always() | WrittenIf(self.planning_time > 0));
  CAIRN_FIELD(checked_states);
}
CAIRN_NAMED_JSON_CODECS(ArmPlan)

CAIRN_FIELDS(SingularityRequestMsg) {
  CAIRN_FIELD(id);
  CAIRN_FIELD(chain, Required());
  CAIRN_FIELD(q, MaxSize(64));
  CAIRN_FIELD_IDL_PRESENT_IF(frame, m.frame() >= 0, Range(-1000, 1000) | IdlAbsentAs(-1));  // IDL: < 0 is the end frame
  CAIRN_FIELD(symbolic);
  CAIRN_FIELD(weights, Size(6));
}

Status ParseStateTransferRequest(std::string_view json, StateTransferRequestMsg* out);
Status ParseNullSpaceStepRequest(std::string_view json, NullSpaceStepRequestMsg* out);
inline Status ParseSingularityRequest(std::string_view json, SingularityRequestMsg* out) {
  return ParseRequestFields(json, out);
}
Status ParseWorkspaceMapRequest(std::string_view json, WorkspaceMapRequestMsg* out);

inline std::string StateTransferReplyToJson(const StateTransferReplyMsg& reply) { return ReplyFieldsToJson(reply); }
inline std::string NullSpaceStepReplyToJson(const NullSpaceStepReplyMsg& reply) { return ReplyFieldsToJson(reply); }
std::string SingularityReplyToJson(const SingularityReplyMsg& reply);
std::string WorkspaceMapReplyToJson(const WorkspaceMapReplyMsg& reply);


}  // namespace cairn::services
