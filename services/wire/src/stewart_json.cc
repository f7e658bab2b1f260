// JSON forms of stewart_check and stewart_fk (docs/queries.md).
#include <cmath>
#include <nlohmann/json.hpp>

#include "cairn/services/stewart_messages.h"
#include "detail/json_custom.h"
#include "detail/json_request.h"

namespace cairn::services {
namespace {

using nlohmann::json;

using detail::JsonError;
using detail::RequireField;
using detail::RequireNumber;

Eigen::Vector3d Vec3(const json& j, const std::string& what) {
  if (!j.is_array() || j.size() != 3) throw JsonError{what + " must be [x, y, z]"};
  return {RequireNumber(j[0], what), RequireNumber(j[1], what), RequireNumber(j[2], what)};
}

geometry::PlatformPose Pose(const json& j, const std::string& what) {
  if (!j.is_object()) throw JsonError{what + " must be {\"position\": [...], \"rpy\": [...]}"};
  detail::CheckKeys(j, {"position", "rpy"}, what);
  geometry::PlatformPose pose;
  pose.p_BP = Vec3(RequireField(j, "position", what), what + ".position");
  pose.rpy = j.contains("rpy") ? Vec3(j["rpy"], what + ".rpy") : Eigen::Vector3d::Zero();
  return pose;
}

StewartPlatformMsg Platform(const json& j) {
  StewartPlatformMsg out;
  if (j.is_string()) {
    out.preset = j.get<std::string>();
    auto p = geometry::PlatformPreset(out.preset);
    if (!p) throw JsonError{"unknown platform preset \"" + out.preset +
                             "\"; known: space_emulator, calibration_study"};
    out.platform = *p;
    return out;
  }
  if (!j.is_object()) throw JsonError{"platform must be a preset name or an object"};
  detail::CheckKeys(j, {"base", "plate", "leg_min", "leg_max", "base_joint_max", "plate_joint_max", "leg_diameter",
                        "interference_clearance"},
                    "platform");
  auto& p = out.platform;
  p.name = "custom";
  const json& base = RequireField(j, "base", "platform");
  const json& plate = RequireField(j, "plate", "platform");
  if (!base.is_array() || base.size() != 6 || !plate.is_array() || plate.size() != 6)
    throw JsonError{"platform.base and platform.plate must each list 6 points [x, y, z]"};
  for (int i = 0; i < 6; ++i) {
    p.p_BBi[i] = Vec3(base[i], "platform.base[" + std::to_string(i) + "]");
    p.p_PPi[i] = Vec3(plate[i], "platform.plate[" + std::to_string(i) + "]");
    p.base_axis_B[i] = Eigen::Vector3d::UnitZ();
    p.plate_axis_P[i] = -Eigen::Vector3d::UnitZ();
  }
  p.leg_min = RequireNumber(RequireField(j, "leg_min", "platform"), "platform.leg_min");
  p.leg_max = RequireNumber(RequireField(j, "leg_max", "platform"), "platform.leg_max");
  p.base_joint_max = j.contains("base_joint_max") ? RequireNumber(j["base_joint_max"], "base_joint_max") : M_PI;
  p.plate_joint_max =
      j.contains("plate_joint_max") ? RequireNumber(j["plate_joint_max"], "plate_joint_max") : M_PI;
  p.leg_diameter = j.contains("leg_diameter") ? RequireNumber(j["leg_diameter"], "leg_diameter") : 0.0;
  p.interference_clearance =
      j.contains("interference_clearance") ? RequireNumber(j["interference_clearance"], "interference_clearance") : 0.0;
  return out;
}

}  // namespace

std::string StewartWorkspaceReplyToJson(const StewartWorkspaceReplyMsg& r) {
  json j;
  j["id"] = r.id;
  j["status"] = std::string(ToString(r.status));
  j["message"] = r.message;
  if (r.status == QueryStatus::kOk) {
    const auto& g = r.grid;
    j["volume"] = g.volume;
    j["reachable_cells"] = g.count;
    j["cells"] = {g.nx, g.ny, g.nz};
    j["resolution"] = g.resolution;
    j["box"] = {{"min", {g.min_corner.x(), g.min_corner.y(), g.min_corner.z()}},
                {"max", {g.max_corner.x(), g.max_corner.y(), g.max_corner.z()}}};
    if (r.orientation_range) {
      const auto& o = *r.orientation_range;
      j["orientation_range"] = {{"feasible_at_zero", o.feasible_at_zero},
                                {"min", {o.min_angle.x(), o.min_angle.y(), o.min_angle.z()}},
                                {"max", {o.max_angle.x(), o.max_angle.y(), o.max_angle.z()}}};
    }
  }
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string QueryErrorToJson(const std::string& id, const std::string& message) {
  json j;
  j["id"] = id;
  j["status"] = "INVALID_REQUEST";
  j["message"] = message;
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

void detail::JsonCustom<StewartPlatformMsg>::Read(const json& j, StewartPlatformMsg& v, const std::string&) {
  v = Platform(j);
}

json detail::JsonCustom<StewartPlatformMsg>::Write(const StewartPlatformMsg& v) {
  if (!v.preset.empty()) return v.preset;
  const auto& p = v.platform;
  json base = json::array(), plate = json::array();
  for (int i = 0; i < 6; ++i) {
    base.push_back(detail::WriteJsonValue(p.p_BBi[i]));
    plate.push_back(detail::WriteJsonValue(p.p_PPi[i]));
  }
  return {{"base", base}, {"plate", plate}, {"leg_min", p.leg_min}, {"leg_max", p.leg_max},
          {"base_joint_max", p.base_joint_max}, {"plate_joint_max", p.plate_joint_max},
          {"leg_diameter", p.leg_diameter}, {"interference_clearance", p.interference_clearance}};
}

void detail::JsonCustom<geometry::PlatformTrajectory>::Read(const json& t, geometry::PlatformTrajectory& traj,
                                                             const std::string& what) {
  if (!t.is_object()) throw JsonError{what + " must be an object"};
  detail::CheckKeys(t, {"from", "to", "duration", "accel_time", "period", "poses"}, what);
  traj = {};
  if (t.contains("period")) traj.period = RequireNumber(t["period"], what + ".period");
  if (t.contains("poses")) {
    if (!t["poses"].is_array()) throw JsonError{what + ".poses must be an array of poses"};
    for (size_t k = 0; k < t["poses"].size(); ++k)
      traj.poses.push_back(Pose(t["poses"][k], what + ".poses[" + std::to_string(k) + "]"));
    if (traj.poses.empty()) throw JsonError{what + ".poses is empty"};
  } else {
    traj.from = Pose(RequireField(t, "from", what), what + ".from");
    traj.to = Pose(RequireField(t, "to", what), what + ".to");
    traj.duration = RequireNumber(RequireField(t, "duration", what), what + ".duration");
    traj.accel_time = t.contains("accel_time") ? RequireNumber(t["accel_time"], what + ".accel_time") : 0.25 * traj.duration;
  }
}

json detail::JsonCustom<geometry::PlatformTrajectory>::Write(const geometry::PlatformTrajectory& v) {
  json j = {{"period", v.period}};
  if (!v.poses.empty()) {
    j["poses"] = detail::WriteJsonValue(v.poses);
  } else {
    j["from"] = detail::WriteJsonValue(v.from);
    j["to"] = detail::WriteJsonValue(v.to);
    j["duration"] = v.duration;
    j["accel_time"] = v.accel_time;
  }
  return j;
}

}  // namespace cairn::services
