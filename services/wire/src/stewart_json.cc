// JSON forms of stewart_check and stewart_fk (docs/queries.md).
#include <cmath>
#include <nlohmann/json.hpp>

#include "cairn/services/stewart_messages.h"
#include "detail/json_request.h"

namespace cairn::services {
namespace {

using nlohmann::json;

using detail::JsonError;
using ParseError = detail::JsonError;

double Number(const json& j, const std::string& what) { return detail::RequireNumber(j, what); }

Eigen::Vector3d Vec3(const json& j, const std::string& what) {
  if (!j.is_array() || j.size() != 3) throw ParseError{what + " must be [x, y, z]"};
  return {Number(j[0], what), Number(j[1], what), Number(j[2], what)};
}

const json& Field(const json& j, const char* name, const std::string& where) {
  return detail::RequireField(j, name, where);
}

geometry::PlatformPose Pose(const json& j, const std::string& what) {
  if (!j.is_object()) throw ParseError{what + " must be {\"position\": [...], \"rpy\": [...]}"};
  detail::CheckKeys(j, {"position", "rpy"}, what);
  geometry::PlatformPose pose;
  pose.p_BP = Vec3(Field(j, "position", what), what + ".position");
  pose.rpy = j.contains("rpy") ? Vec3(j["rpy"], what + ".rpy") : Eigen::Vector3d::Zero();
  return pose;
}

StewartPlatformMsg Platform(const json& j) {
  StewartPlatformMsg out;
  if (j.is_string()) {
    out.preset = j.get<std::string>();
    auto p = geometry::PlatformPreset(out.preset);
    if (!p) throw ParseError{"unknown platform preset \"" + out.preset +
                             "\"; known: space_emulator, calibration_study"};
    out.platform = *p;
    return out;
  }
  if (!j.is_object()) throw ParseError{"platform must be a preset name or an object"};
  detail::CheckKeys(j, {"base", "plate", "leg_min", "leg_max", "base_joint_max", "plate_joint_max", "leg_diameter",
                        "interference_clearance"},
                    "platform");
  auto& p = out.platform;
  p.name = "custom";
  const json& base = Field(j, "base", "platform");
  const json& plate = Field(j, "plate", "platform");
  if (!base.is_array() || base.size() != 6 || !plate.is_array() || plate.size() != 6)
    throw ParseError{"platform.base and platform.plate must each list 6 points [x, y, z]"};
  for (int i = 0; i < 6; ++i) {
    p.p_BBi[i] = Vec3(base[i], "platform.base[" + std::to_string(i) + "]");
    p.p_PPi[i] = Vec3(plate[i], "platform.plate[" + std::to_string(i) + "]");
    p.base_axis_B[i] = Eigen::Vector3d::UnitZ();
    p.plate_axis_P[i] = -Eigen::Vector3d::UnitZ();
  }
  p.leg_min = Number(Field(j, "leg_min", "platform"), "platform.leg_min");
  p.leg_max = Number(Field(j, "leg_max", "platform"), "platform.leg_max");
  p.base_joint_max = j.contains("base_joint_max") ? Number(j["base_joint_max"], "base_joint_max") : M_PI;
  p.plate_joint_max =
      j.contains("plate_joint_max") ? Number(j["plate_joint_max"], "plate_joint_max") : M_PI;
  p.leg_diameter = j.contains("leg_diameter") ? Number(j["leg_diameter"], "leg_diameter") : 0.0;
  p.interference_clearance =
      j.contains("interference_clearance") ? Number(j["interference_clearance"], "interference_clearance") : 0.0;
  return out;
}

json PoseJson(const geometry::PlatformPose& p) {
  return {{"position", {p.p_BP.x(), p.p_BP.y(), p.p_BP.z()}}, {"rpy", {p.rpy.x(), p.rpy.y(), p.rpy.z()}}};
}

template <typename Fn>
bool Guarded(std::string_view text, std::string* id, std::string* error, Fn&& fn) {
  return detail::ParseRequestObject(text, id, error, std::forward<Fn>(fn));
}

}  // namespace

bool ParseStewartCheckRequest(std::string_view text, StewartCheckRequestMsg* out, std::string* error) {
  *out = StewartCheckRequestMsg{};
  return Guarded(text, &out->id, error, [&](const json& j) {
    detail::CheckKeys(j, {"type", "id", "platform", "pose", "trajectory"});
    out->platform = Platform(Field(j, "platform", ""));
    if (j.contains("pose")) out->pose = Pose(j["pose"], "pose");
    if (j.contains("trajectory")) {
      const json& t = j["trajectory"];
      detail::CheckKeys(t, {"from", "to", "duration", "accel_time", "period", "poses"}, "trajectory");
      geometry::PlatformTrajectory traj;
      if (t.contains("period")) traj.period = Number(t["period"], "trajectory.period");
      if (t.contains("poses")) {
        if (!t["poses"].is_array()) throw ParseError{"trajectory.poses must be an array of poses"};
        for (size_t k = 0; k < t["poses"].size(); ++k)
          traj.poses.push_back(Pose(t["poses"][k], "trajectory.poses[" + std::to_string(k) + "]"));
        if (traj.poses.empty()) throw ParseError{"trajectory.poses is empty"};
      } else {
        traj.from = Pose(Field(t, "from", "trajectory"), "trajectory.from");
        traj.to = Pose(Field(t, "to", "trajectory"), "trajectory.to");
        traj.duration = Number(Field(t, "duration", "trajectory"), "trajectory.duration");
        traj.accel_time = t.contains("accel_time") ? Number(t["accel_time"], "trajectory.accel_time")
                                                   : 0.25 * traj.duration;
      }
      out->trajectory = traj;
    }
  });
}

bool ParseStewartFkRequest(std::string_view text, StewartFkRequestMsg* out, std::string* error) {
  *out = StewartFkRequestMsg{};
  return Guarded(text, &out->id, error, [&](const json& j) {
    detail::CheckKeys(j, {"type", "id", "platform", "leg_lengths", "initial_pose", "all"});
    out->platform = Platform(Field(j, "platform", ""));
    const json& legs = Field(j, "leg_lengths", "");
    if (!legs.is_array()) throw ParseError{"leg_lengths must be an array of 6 numbers"};
    for (size_t i = 0; i < legs.size(); ++i)
      out->leg_lengths.push_back(Number(legs[i], "leg_lengths[" + std::to_string(i) + "]"));
    if (j.contains("initial_pose")) out->initial_pose = Pose(j["initial_pose"], "initial_pose");
    if (j.contains("all")) out->all = j["all"].get<bool>();
  });
}

bool ParseStewartCalibrateRequest(std::string_view text, StewartCalibrateRequestMsg* out,
                                  std::string* error) {
  *out = StewartCalibrateRequestMsg{};
  return Guarded(text, &out->id, error, [&](const json& j) {
    detail::CheckKeys(j, {"type", "id", "platform", "measurements", "method", "max_iterations"});
    out->platform = Platform(Field(j, "platform", ""));
    const json& ms = Field(j, "measurements", "");
    if (!ms.is_array()) throw ParseError{"measurements must be an array"};
    for (size_t k = 0; k < ms.size(); ++k) {
      const std::string where = "measurements[" + std::to_string(k) + "]";
      detail::CheckKeys(ms[k], {"pose", "leg_lengths"}, where);
      geometry::PoseMeasurement m;
      m.pose = Pose(Field(ms[k], "pose", where), where + ".pose");
      const json& legs = Field(ms[k], "leg_lengths", where);
      if (!legs.is_array() || legs.size() != 6) throw ParseError{where + ".leg_lengths must have 6 numbers"};
      for (int i = 0; i < 6; ++i) m.readings[i] = Number(legs[i], where + ".leg_lengths");
      out->measurements.push_back(m);
    }
    if (j.contains("method")) out->method = j["method"].get<std::string>();
    if (j.contains("max_iterations")) out->max_iterations = detail::RequireInt(j["max_iterations"], "max_iterations", 0, 1000);
  });
}

bool ParseStewartWorkspaceRequest(std::string_view text, StewartWorkspaceRequestMsg* out,
                                  std::string* error) {
  *out = StewartWorkspaceRequestMsg{};
  return Guarded(text, &out->id, error, [&](const json& j) {
    detail::CheckKeys(j, {"type", "id", "platform", "rpy", "resolution", "box", "orientation_at"});
    out->platform = Platform(Field(j, "platform", ""));
    if (j.contains("rpy")) out->rpy = Vec3(j["rpy"], "rpy");
    if (j.contains("resolution")) out->resolution = Number(j["resolution"], "resolution");
    if (j.contains("box")) {
      detail::CheckKeys(j["box"], {"min", "max"}, "box");
      out->box = std::make_pair(Vec3(Field(j["box"], "min", "box"), "box.min"),
                                Vec3(Field(j["box"], "max", "box"), "box.max"));
    }
    if (j.contains("orientation_at")) out->orientation_at = Vec3(j["orientation_at"], "orientation_at");
  });
}

std::string StewartCalibrateReplyToJson(const StewartCalibrateReplyMsg& r) {
  json j;
  j["id"] = r.id;
  j["status"] = std::string(ToString(r.status));
  j["message"] = r.message;
  if (r.status == QueryStatus::kOk) {
    j["base"] = json::array();
    j["plate"] = json::array();
    for (int i = 0; i < 6; ++i) {
      j["base"].push_back({r.params.b[i].x(), r.params.b[i].y(), r.params.b[i].z()});
      j["plate"].push_back({r.params.p[i].x(), r.params.p[i].y(), r.params.p[i].z()});
    }
    j["offsets"] = std::vector<double>(r.params.offset.begin(), r.params.offset.end());
  }
  j["iterations"] = r.iterations;
  j["converged"] = r.converged;
  j["rms_history"] = r.rms_history;
  j["forward_solves"] = r.forward_solves;
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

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

std::string StewartCheckReplyToJson(const StewartCheckReplyMsg& r) {
  json j;
  j["id"] = r.id;
  j["status"] = std::string(ToString(r.status));
  j["message"] = r.message;
  j["feasible"] = r.feasible;
  j["leg_lengths"] = r.leg_lengths;
  j["samples"] = r.samples;
  j["violations"] = json::array();
  for (const auto& v : r.violations)
    j["violations"].push_back({{"constraint", v.constraint}, {"legs", v.legs}, {"margin", v.margin},
                               {"time", v.time}});
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string StewartFkReplyToJson(const StewartFkReplyMsg& r) {
  json j;
  j["id"] = r.id;
  j["status"] = std::string(ToString(r.status));
  j["message"] = r.message;
  j["poses"] = json::array();
  for (const auto& s : r.poses) {
    json p = PoseJson(s.pose);
    p["residual"] = s.residual;
    j["poses"].push_back(p);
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

}  // namespace cairn::services
