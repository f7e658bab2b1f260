// Moving-object query handlers (Allen et al. 1991): arc_length_estimate, predict, predict_intercept.
#include <cmath>

#include "cairn/geometry/polygon.h"
#include "cairn/geometry/stewart.h"
#include "cairn/planning/arm_interception.h"
#include "cairn/planning/interception.h"
#include "cairn/services/handlers.h"
#include "cairn/services/tracking_queries.h"

namespace cairn::services {

using geometry::FullPrecision;

// Positive moments with s2 >= s1; the filter's attenuation and transition; the interception
// horizon and, without an arm, the robot's position and speed, with an arm its chain, joints,
// poses and joint speed.
Status Validate(const ArcLengthRequestMsg& r, const QueryContext&) {
  if (!(std::isfinite(r.s1) && std::isfinite(r.s2) && r.s1 > 0 && r.s2 > 0))
    return Error{"s1 and s2 must be finite and > 0, got " + FullPrecision(r.s1) + ", " + FullPrecision(r.s2)};
  if (r.s2 < r.s1)
    return Error{"s2 = sqrt(E[s^2]) cannot be below s1 = E[s]: got s1 " + FullPrecision(r.s1) + ", s2 " +
                 FullPrecision(r.s2)};
  return Status();
}

Status Validate(const PredictRequestMsg& r, const QueryContext&) {
  if (!(r.attenuation > 0 && r.attenuation < 200 && r.transition > 0.001 && r.transition < 1))
    return Error{"attenuation must be in (0, 200) dB and transition in (0.001, 1)"};
  return Status();
}

Status Normalize(InterceptRequestMsg* r, const QueryContext&) {
  if (!r->arm) return Status();
  if (Status st = ResolveArmPreset(&r->arm->chain); !st.ok()) return Error{"arm." + st.message()};
  return Status();
}

Status Validate(const InterceptRequestMsg& r, const QueryContext&) {
  if (!(r.horizon > 0 && r.horizon <= 3600)) return Error{"horizon must be in (0, 3600] s"};
  if (!r.arm && (!r.robot.allFinite() || !(r.max_speed > 0) || !std::isfinite(r.max_speed)))
    return Error{"robot must be finite, max_speed > 0 and horizon in (0, 3600] s"};
  if (!r.arm) return Status();
  const InterceptArmMsg& arm = *r.arm;
  if (Status e = geometry::ValidateChain(arm.chain.chain); !e.ok()) return Error{"arm.chain: " + e.message()};
  CAIRN_RETURN_IF_ERROR(geometry::ValidateJointVector(arm.chain.chain, arm.q, "arm.q"));
  for (const PoseRpyMsg* pose : {&arm.base, &arm.tool, &arm.grasp})
    if (!pose->position.allFinite() || !pose->rpy.allFinite()) return Error{"arm base, tool and grasp poses must be finite"};
  if (!(arm.max_joint_speed > 0) || !std::isfinite(arm.max_joint_speed))
    return Error{"arm.max_joint_speed must be positive, got " + FullPrecision(arm.max_joint_speed)};
  return Status();
}

ArcLengthReplyMsg HandleArcLength(const ArcLengthRequestMsg& r) {
  ArcLengthReplyMsg out;
  out.id = r.id;
  const auto e = perception::EstimateArcLength(r.s1, r.s2);
  out.s0 = e->s0;
  out.sigma = e->sigma;
  out.status = QueryStatus::kOk;
  out.message = r.s2 / r.s1 >= 2 / std::sqrt(M_PI) ? "moment ratio at or above 2/sqrt(pi): s0 = 0"
                                                   : "inverted eq. 16-18";
  return out;
}

PredictReplyMsg HandlePredict(const PredictRequestMsg& r) {
  PredictReplyMsg out;
  out.id = r.id;
  auto p = perception::PredictTrack(r.samples, r.horizon,
                                    perception::DesignKaiser(r.attenuation, r.transition));
  if (!p) {
    out.message = p.message();
    return out;
  }
  out.prediction = *p;
  out.status = QueryStatus::kOk;
  out.message = "predicted " + FullPrecision(r.horizon) + " s ahead";
  return out;
}

namespace {

// Figure 11 interception with an arm: Obj(t) from the predicted arc, x along its tangent.
InterceptReplyMsg InterceptWithArm(const InterceptRequestMsg& r, const perception::Prediction& pred) {
  InterceptReplyMsg out;
  out.id = r.id;
  const InterceptArmMsg& arm = *r.arm;
  planning::ArmInterceptProblem p;
  p.chain = arm.chain.chain;
  p.q_now = arm.q;
  p.X_WS = geometry::PoseFromRpy(arm.base.position, arm.base.rpy);
  p.X_MT = geometry::PoseFromRpy(arm.tool.position, arm.tool.rpy);
  p.X_OG = geometry::PoseFromRpy(arm.grasp.position, arm.grasp.rpy);
  p.max_joint_speed = arm.max_joint_speed;
  p.horizon = r.horizon;
  auto object_at = [&](double t) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = perception::Extrapolate(pred, t);
    const double heading = pred.heading_last + pred.curvature * pred.speed * t;
    X.linear() = Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return X;
  };
  const auto meet = planning::EarliestArmInterception(object_at, p);
  if (!meet.found) {
    out.status = QueryStatus::kNoSolution;
    out.message = meet.reason;
    return out;
  }
  out.status = QueryStatus::kOk;
  out.arm = true;
  out.time = meet.time;
  out.point = meet.X_WO.translation();
  out.joint_solution = meet.q;
  out.T6 = meet.T6.matrix();
  out.gripper_yaw = meet.gripper_yaw;
  out.sigma_min = meet.sigma_min;
  out.joint_time = meet.joint_time;
  out.message = "earliest arm interception (Figure 11: T6 = Base^-1 Obj Grasp Tool^-1), gripper aligned with the tangent";
  return out;
}

}  // namespace

InterceptReplyMsg Handle(const InterceptRequestMsg& r, const QueryContext&) {
  InterceptReplyMsg out;
  out.id = r.id;
  auto p = perception::PredictTrack(r.samples, 0.0, perception::DesignKaiser(30, 0.05));
  if (!p) {
    out.message = p.message();
    return out;
  }
  if (r.arm) return InterceptWithArm(r, *p);
  const auto meet = planning::EarliestInterception(
      [&](double t) { return perception::Extrapolate(*p, t); }, r.robot, r.max_speed, r.horizon);
  if (!meet.found) {
    out.status = QueryStatus::kNoSolution;
    out.message = "the object stays out of reach within " + FullPrecision(r.horizon) + " s";
    return out;
  }
  out.status = QueryStatus::kOk;
  out.time = meet.time;
  out.point = meet.point;
  out.robot_speed = meet.robot_speed;
  out.message = "earliest interception";
  return out;
}

InterceptReplyMsg HandleIntercept(const InterceptRequestMsg& r) { return Answer<InterceptQuery>(r, QueryContext{}); }

}  // namespace cairn::services
