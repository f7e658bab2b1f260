// JSON forms of the moving-object queries (docs/queries.md).
#include <cmath>
#include <nlohmann/json.hpp>

#include "cairn/services/tracking_messages.h"
#include "detail/arm_json.h"
#include "detail/json_custom.h"
#include "detail/json_request.h"

namespace cairn::services {
namespace {

using nlohmann::json;
using geometry::FullPrecision;

using detail::JsonError;
using detail::RequireField;
using detail::RequireNumber;

std::vector<perception::TrackSample> Samples(const json& j) {
  if (!j.is_array()) throw JsonError{"samples must be an array of [t, x, y, z]"};
  if (j.size() > 100000) throw JsonError{"more than 100000 samples"};
  std::vector<perception::TrackSample> out;
  for (size_t k = 0; k < j.size(); ++k) {
    const std::string what = "samples[" + std::to_string(k) + "]";
    if (!j[k].is_array() || j[k].size() != 4) throw JsonError{what + " must be [t, x, y, z]"};
    out.push_back({RequireNumber(j[k][0], what), {RequireNumber(j[k][1], what), RequireNumber(j[k][2], what), RequireNumber(j[k][3], what)}});
  }
  return out;
}

}  // namespace


Status ParseInterceptRequest(std::string_view text, InterceptRequestMsg* out) {
  *out = {};
  return detail::ParseRequestObject(text, &out->id, [&](const json& j) {
    detail::CheckKeys(j, {"type", "id", "samples", "arm", "robot", "max_speed", "horizon"});
    out->samples = Samples(RequireField(j, "samples"));
    if (j.contains("arm")) {
      const json& a = j["arm"];
      detail::CheckKeys(a, {"chain", "q", "base", "tool", "grasp", "max_joint_speed"}, "arm");
      InterceptArmMsg arm;
      arm.chain = detail::ParseArmChain(RequireField(a, "chain"));
      arm.q = detail::RequireVector(RequireField(a, "q"), "arm.q", 0, 64);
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
      if (a.contains("max_joint_speed")) arm.max_joint_speed = RequireNumber(a["max_joint_speed"], "arm.max_joint_speed");
      out->arm = arm;
    } else {
      const json& r = RequireField(j, "robot");
      if (!r.is_array() || r.size() != 3) throw JsonError{"robot must be [x, y, z]"};
      out->robot = {RequireNumber(r[0], "robot"), RequireNumber(r[1], "robot"), RequireNumber(r[2], "robot")};
      out->max_speed = RequireNumber(RequireField(j, "max_speed"), "max_speed");
    }
    if (j.contains("horizon")) out->horizon = RequireNumber(j["horizon"], "horizon");
  });
}

void detail::JsonCustom<perception::TrackSample>::Read(const json& j, perception::TrackSample& v,
                                                       const std::string& what) {
  if (!j.is_array() || j.size() != 4) throw JsonError{what + " must be [t, x, y, z]"};
  v = {RequireNumber(j[0], what), {RequireNumber(j[1], what), RequireNumber(j[2], what), RequireNumber(j[3], what)}};
}

json detail::JsonCustom<perception::TrackSample>::Write(const perception::TrackSample& v) {
  return {detail::NumberToJson(v.t), detail::NumberToJson(v.p_W.x()), detail::NumberToJson(v.p_W.y()),
          detail::NumberToJson(v.p_W.z())};
}

}  // namespace cairn::services
