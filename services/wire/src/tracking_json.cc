// JSON forms of the moving-object queries (docs/queries.md).
#include <cmath>
#include <nlohmann/json.hpp>

#include "cairn/services/tracking_messages.h"
#include "detail/arm_json.h"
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
