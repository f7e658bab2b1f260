#include <cmath>
#include <nlohmann/json.hpp>

#include "cairn/geometry/polygon.h"
#include "cairn/geometry/stewart.h"
#include "cairn/planning/arm_interception.h"
#include "cairn/planning/interception.h"
#include "detail/arm_json.h"
#include "cairn/services/tracking_messages.h"
#include "detail/json_request.h"

namespace cairn::services {
namespace {

using nlohmann::json;
using geometry::FullPrecision;

using Bad = detail::JsonError;

double Num(const json& j, const std::string& what) { return detail::RequireNumber(j, what); }
const json& Req(const json& j, const char* name) { return detail::RequireField(j, name); }

std::vector<perception::TrackSample> Samples(const json& j) {
  if (!j.is_array()) throw Bad{"samples must be an array of [t, x, y, z]"};
  if (j.size() > 100000) throw Bad{"more than 100000 samples"};
  std::vector<perception::TrackSample> out;
  for (size_t k = 0; k < j.size(); ++k) {
    const std::string what = "samples[" + std::to_string(k) + "]";
    if (!j[k].is_array() || j[k].size() != 4) throw Bad{what + " must be [t, x, y, z]"};
    out.push_back({Num(j[k][0], what), {Num(j[k][1], what), Num(j[k][2], what), Num(j[k][3], what)}});
  }
  return out;
}

template <typename Fn>
bool Guard(std::string_view text, std::string* id, std::string* error, Fn&& fn) {
  return detail::ParseRequestObject(text, id, error, std::forward<Fn>(fn));
}

json V3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

json Header(const std::string& id, QueryStatus status, const std::string& message) {
  return {{"id", id}, {"status", std::string(ToString(status))}, {"message", message}};
}

}  // namespace

ArcLengthReplyMsg HandleArcLength(const ArcLengthRequestMsg& r) {
  ArcLengthReplyMsg out;
  out.id = r.id;
  if (!(std::isfinite(r.s1) && std::isfinite(r.s2) && r.s1 > 0 && r.s2 > 0)) {
    out.message = "s1 and s2 must be finite and > 0, got " + FullPrecision(r.s1) + ", " +
                  FullPrecision(r.s2);
    return out;
  }
  if (r.s2 < r.s1) {
    out.message = "s2 = sqrt(E[s^2]) cannot be below s1 = E[s]: got s1 " + FullPrecision(r.s1) +
                  ", s2 " + FullPrecision(r.s2);
    return out;
  }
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
  if (!(r.attenuation > 0 && r.attenuation < 200 && r.transition > 0.001 && r.transition < 1)) {
    out.message = "attenuation must be in (0, 200) dB and transition in (0.001, 1)";
    return out;
  }
  std::string error;
  auto p = perception::PredictTrack(r.samples, r.horizon,
                                    perception::DesignKaiser(r.attenuation, r.transition), &error);
  if (!p) {
    out.message = error;
    return out;
  }
  out.prediction = *p;
  out.status = QueryStatus::kOk;
  out.message = "predicted " + FullPrecision(r.horizon) + " s ahead";
  return out;
}

namespace {

Eigen::Isometry3d PoseOf(const Eigen::Vector3d& p, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = p;
  X.linear() = geometry::RotationFromRpy(rpy);
  return X;
}

// Figure 11 interception with an arm: Obj(t) from the predicted arc, x along its tangent.
InterceptReplyMsg InterceptWithArm(const InterceptRequestMsg& r, const perception::Prediction& pred) {
  InterceptReplyMsg out;
  out.id = r.id;
  InterceptArmMsg arm = *r.arm;
  std::string error;
  if (!ResolveArmChain(&arm.chain, &error)) {
    out.message = "arm." + error;
    return out;
  }
  if (auto e = geometry::ValidateJointVector(arm.chain.chain, arm.q, "arm.q")) {
    out.message = *e;
    return out;
  }
  for (const Eigen::Vector3d* v : {&arm.base_position, &arm.base_rpy, &arm.tool_position, &arm.tool_rpy,
                                   &arm.grasp_position, &arm.grasp_rpy})
    if (!v->allFinite()) {
      out.message = "arm base, tool and grasp poses must be finite";
      return out;
    }
  if (!(arm.max_joint_speed > 0) || !std::isfinite(arm.max_joint_speed)) {
    out.message = "arm.max_joint_speed must be positive, got " + FullPrecision(arm.max_joint_speed);
    return out;
  }
  planning::ArmInterceptProblem p;
  p.chain = arm.chain.chain;
  p.q_now = arm.q;
  p.X_WS = PoseOf(arm.base_position, arm.base_rpy);
  p.X_MT = PoseOf(arm.tool_position, arm.tool_rpy);
  p.X_OG = PoseOf(arm.grasp_position, arm.grasp_rpy);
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

InterceptReplyMsg HandleIntercept(const InterceptRequestMsg& r) {
  InterceptReplyMsg out;
  out.id = r.id;
  if (!(r.horizon > 0 && r.horizon <= 3600)) {
    out.message = "horizon must be in (0, 3600] s";
    return out;
  }
  if (!r.arm && (!r.robot.allFinite() || !(r.max_speed > 0) || !std::isfinite(r.max_speed))) {
    out.message = "robot must be finite, max_speed > 0 and horizon in (0, 3600] s";
    return out;
  }
  std::string error;
  auto p = perception::PredictTrack(r.samples, 0.0, perception::DesignKaiser(30, 0.05), &error);
  if (!p) {
    out.message = error;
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

bool ParseArcLengthRequest(std::string_view text, ArcLengthRequestMsg* out, std::string* error) {
  *out = {};
  return Guard(text, &out->id, error, [&](const json& j) {
    detail::CheckKeys(j, {"type", "id", "s1", "s2"});
    out->s1 = Num(Req(j, "s1"), "s1");
    out->s2 = Num(Req(j, "s2"), "s2");
  });
}

bool ParsePredictRequest(std::string_view text, PredictRequestMsg* out, std::string* error) {
  *out = {};
  return Guard(text, &out->id, error, [&](const json& j) {
    detail::CheckKeys(j, {"type", "id", "samples", "horizon", "attenuation", "transition"});
    out->samples = Samples(Req(j, "samples"));
    out->horizon = Num(Req(j, "horizon"), "horizon");
    if (j.contains("attenuation")) out->attenuation = Num(j["attenuation"], "attenuation");
    if (j.contains("transition")) out->transition = Num(j["transition"], "transition");
  });
}

bool ParseInterceptRequest(std::string_view text, InterceptRequestMsg* out, std::string* error) {
  *out = {};
  return Guard(text, &out->id, error, [&](const json& j) {
    detail::CheckKeys(j, {"type", "id", "samples", "arm", "robot", "max_speed", "horizon"});
    out->samples = Samples(Req(j, "samples"));
    if (j.contains("arm")) {
      const json& a = j["arm"];
      detail::CheckKeys(a, {"chain", "q", "base", "tool", "grasp", "max_joint_speed"}, "arm");
      InterceptArmMsg arm;
      arm.chain = detail::ParseArmChain(Req(a, "chain"));
      arm.q = detail::RequireVector(Req(a, "q"), "arm.q", 0, 64);
      auto pose = [&](const char* name, Eigen::Vector3d* p, Eigen::Vector3d* rpy) {
        if (!a.contains(name)) return;
        const json& x = a[name];
        detail::CheckKeys(x, {"position", "rpy"}, std::string("arm.") + name);
        if (x.contains("position")) *p = detail::RequireVector(x["position"], std::string("arm.") + name + ".position", 3);
        if (x.contains("rpy")) *rpy = detail::RequireVector(x["rpy"], std::string("arm.") + name + ".rpy", 3);
      };
      pose("base", &arm.base_position, &arm.base_rpy);
      pose("tool", &arm.tool_position, &arm.tool_rpy);
      pose("grasp", &arm.grasp_position, &arm.grasp_rpy);
      if (a.contains("max_joint_speed")) arm.max_joint_speed = Num(a["max_joint_speed"], "arm.max_joint_speed");
      out->arm = arm;
    } else {
      const json& r = Req(j, "robot");
      if (!r.is_array() || r.size() != 3) throw Bad{"robot must be [x, y, z]"};
      out->robot = {Num(r[0], "robot"), Num(r[1], "robot"), Num(r[2], "robot")};
      out->max_speed = Num(Req(j, "max_speed"), "max_speed");
    }
    if (j.contains("horizon")) out->horizon = Num(j["horizon"], "horizon");
  });
}

std::string ArcLengthReplyToJson(const ArcLengthReplyMsg& r) {
  json j = Header(r.id, r.status, r.message);
  if (r.status == QueryStatus::kOk) j["s0"] = r.s0, j["sigma"] = r.sigma;
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string PredictReplyToJson(const PredictReplyMsg& r) {
  json j = Header(r.id, r.status, r.message);
  if (r.status == QueryStatus::kOk) {
    const auto& p = r.prediction;
    j["position"] = V3(p.position);
    j["velocity"] = V3(p.velocity);
    j["curvature"] = p.curvature;
    j["s0"] = p.s0;
    j["sigma"] = p.sigma;
    j["phi0"] = p.phi0;
    j["stride"] = p.stride;
  }
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string InterceptReplyToJson(const InterceptReplyMsg& r) {
  json j = Header(r.id, r.status, r.message);
  if (r.status == QueryStatus::kOk) {
    j["time"] = r.time;
    j["point"] = V3(r.point);
    if (r.arm) {
      j["joint_solution"] = detail::ToJson(r.joint_solution);
      j["T6"] = detail::ToJson(Eigen::MatrixXd(r.T6));
      j["gripper_yaw"] = r.gripper_yaw;
      j["sigma_min"] = r.sigma_min;
      j["joint_time"] = r.joint_time;
    } else {
      j["robot_speed"] = r.robot_speed;
    }
  }
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace cairn::services
