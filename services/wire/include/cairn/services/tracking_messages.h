#pragma once
// Moving-object queries (Allen, Timcenko, Yoshimi & Michelman 1991): arc_length_estimate,
// predict and predict_intercept. JSON forms in docs/queries.md; IDL in proto/cairn.idl.
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/perception/arc_length_filter.h"
#include "cairn/services/arm_messages.h"
#include "cairn/services/fields.h"
#include "cairn/services/stewart_messages.h"  // QueryStatus

namespace cairn::services {

struct ArcLengthRequestMsg {
  std::string id;
  double s1 = 0, s2 = 0;  // E[s] and sqrt(E[s^2])
};
struct ArcLengthReplyMsg : ReplyHeader {
  double s0 = 0, sigma = 0;
};

struct PredictRequestMsg {
  std::string id;
  std::vector<perception::TrackSample> samples;
  double horizon = 0;
  double attenuation = 30, transition = 0.05;  // Kaiser design (the paper's A, dw)
};
struct PredictReplyMsg : ReplyHeader {
  perception::Prediction prediction;
};

/// The arm of Allen et al.'s Figure 11: Base (W -> shoulder), Tool (flange -> gripper) and Grasp
/// (object -> grasp frame) as position + rpy (R = Rz(yaw) Ry(pitch) Rx(roll)).
struct PoseRpyMsg {
  Eigen::Vector3d position = Eigen::Vector3d::Zero(), rpy = Eigen::Vector3d::Zero();
};
struct InterceptArmMsg {
  ArmChainMsg chain;
  Eigen::VectorXd q;
  PoseRpyMsg base, tool;
  PoseRpyMsg grasp{Eigen::Vector3d::Zero(), Eigen::Vector3d(M_PI, 0, 0)};
  double max_joint_speed = 1.0;
};

struct InterceptRequestMsg {
  std::string id;
  std::vector<perception::TrackSample> samples;
  Eigen::Vector3d robot = Eigen::Vector3d::Zero();
  double max_speed = 0, horizon = 10;
  std::optional<InterceptArmMsg> arm;  // set: intercept with this arm instead of a point robot
};
struct InterceptReplyMsg : ReplyHeader {
  double time = 0, robot_speed = 0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  // Arm interception only:
  bool arm = false;
  Eigen::VectorXd joint_solution;
  Eigen::Matrix4d T6 = Eigen::Matrix4d::Identity();
  double gripper_yaw = 0, sigma_min = 0, joint_time = 0;
};


CAIRN_FIELDS(ArcLengthRequestMsg) {
  CAIRN_FIELD(id);
  CAIRN_FIELD(s1, Required());
  CAIRN_FIELD(s2, Required());
}
CAIRN_FIELDS(ArcLengthReplyMsg) {
  CAIRN_REPLY_HEADER_FIELDS();
  CAIRN_FIELD(s0);
  CAIRN_FIELD(sigma);
}

/// JSON: `[t, x, y, z]` (detail/json_custom.h); IDL: TrackSample4.
CAIRN_FIELDS(perception::TrackSample) {
  CAIRN_FIELD(t);
  CAIRN_FIELD_AT(position, p_W);
}
CAIRN_FIELDS(PredictRequestMsg) {
  CAIRN_FIELD(id);
  CAIRN_FIELD(samples, Required());
  CAIRN_FIELD(horizon, Required());
  CAIRN_FIELD(attenuation, DefaultWhenNonPositive());
  CAIRN_FIELD(transition, DefaultWhenNonPositive());
}
CAIRN_FIELDS(perception::Prediction) {
  CAIRN_FIELD(position);
  CAIRN_FIELD(velocity);
  CAIRN_FIELD(curvature);
  CAIRN_FIELD(s0);
  CAIRN_FIELD(sigma);
  CAIRN_FIELD(phi0);
  CAIRN_FIELD(stride);
}
CAIRN_FIELDS(PredictReplyMsg) {
  CAIRN_REPLY_HEADER_FIELDS();
  CAIRN_FIELD_FLAT(prediction);
}

CAIRN_FIELDS(InterceptReplyMsg) {
  CAIRN_REPLY_HEADER_FIELDS();
  CAIRN_FIELD(time);
  CAIRN_FIELD(point);
  CAIRN_FIELD(robot_speed, WrittenIf(!self.arm));
  CAIRN_FIELD(arm, WrittenIf(false));  // JSON: the arm fields' presence says it
  CAIRN_FIELD(joint_solution, WrittenIf(self.arm));
  CAIRN_FIELD(T6, WrittenIf(self.arm));
  CAIRN_FIELD(gripper_yaw, WrittenIf(self.arm));
  CAIRN_FIELD(sigma_min, WrittenIf(self.arm));
  CAIRN_FIELD(joint_time, WrittenIf(self.arm));
}

/// JSON {"position": [x, y, z], "rpy": [r, p, y]}, each optional; IDL Pose6.
CAIRN_FIELDS(PoseRpyMsg) {
  CAIRN_FIELD(position);
  CAIRN_FIELD(rpy);
}
/// JSON: the request's "arm" object; IDL: the request's own arm_chain, arm_q, base, tool, grasp
/// and max_joint_speed members, present when has_arm.
CAIRN_FIELDS(InterceptArmMsg) {
  CAIRN_FIELD_IDL(chain, chain, arm_chain, Required());
  CAIRN_FIELD_IDL(q, q, arm_q, Required() | MaxSize(64));
  CAIRN_FIELD(base);
  CAIRN_FIELD(tool);
  CAIRN_FIELD(grasp);
  CAIRN_FIELD(max_joint_speed);
}
/// `robot` and `max_speed` are needed without an arm (Validate: a cross-field rule).
CAIRN_FIELDS(InterceptRequestMsg) {
  CAIRN_FIELD(id);
  CAIRN_FIELD(samples, Required());
  CAIRN_FIELD(robot);
  CAIRN_FIELD(max_speed);
  CAIRN_FIELD(horizon, DefaultWhenNonPositive());
  CAIRN_FIELD_IDL_FLAT_IF(arm, arm, has_arm);
}

CAIRN_NAMED_JSON_CODECS(ArcLength)
CAIRN_NAMED_JSON_CODECS(Predict)
CAIRN_NAMED_JSON_CODECS(Intercept)

}  // namespace cairn::services
