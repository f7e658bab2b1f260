// JSON forms of the arm queries (docs/queries.md).
#include <nlohmann/json.hpp>
#include <cstdlib>
#include <sstream>

#include "cairn/services/arm_messages.h"
#include "cairn/services/json_codec.h"
#include "detail/arm_json.h"
#include "detail/json_custom.h"
#include "detail/json_request.h"
#include "cairn/geometry/polygon.h"

namespace cairn::services {
namespace {

using nlohmann::json;
using detail::JsonError;
using detail::RequireField;
using detail::RequireMatrix;
using detail::RequireNumber;
using detail::RequireVector;

Eigen::Vector3d Vec3(const json& j, const std::string& what) { return RequireVector(j, what, 3); }

/// A DH entry: a number, or (symbolic mode) a parameter name.
double DhEntry(const json& j, const std::string& what, std::string* text, bool* named) {
  if (j.is_string()) {
    double v;
    if (detail::JsonNumber(j, &v)) {
      *text = geometry::FullPrecision(v);
      return v;
    }
    *text = j.get<std::string>();
    *named = true;
    return 0;
  }
  const double v = RequireNumber(j, what);
  *text = geometry::FullPrecision(v);
  return v;
}

ArmChainMsg ParseChain(const json& j) {
  ArmChainMsg m;
  if (j.is_string()) {
    m.preset = j.get<std::string>();
    return m;
  }
  if (!j.is_object()) throw JsonError{"chain must be an object {\"dh\": [...]} or a preset name"};
  detail::CheckKeys(j, {"preset", "dh", "limits", "capsules"}, "chain");
  if (j.contains("preset")) {
    m.preset = j["preset"].get<std::string>();
    return m;
  }
  const json& dh = RequireField(j, "dh", "chain");
  if (!dh.is_array() || dh.empty() || dh.size() > 64) throw JsonError{"chain.dh must be an array of 1..64 joints"};
  for (size_t i = 0; i < dh.size(); ++i) {
    const std::string w = "chain.dh[" + std::to_string(i) + "]";
    const json& e = dh[i];
    if (!e.is_object()) throw JsonError{w + " must be an object"};
    detail::CheckKeys(e, {"joint", "d", "theta", "a", "alpha"}, w);
    geometry::DhJoint joint;
    geometry::SymbolicDhJoint text;
    const std::string type = e.value("joint", std::string("R"));
    if (type == "R" || type == "r") joint.type = geometry::JointType::kRevolute;
    else if (type == "P" || type == "p") joint.type = geometry::JointType::kPrismatic;
    else throw JsonError{w + ".joint must be \"R\" or \"P\", got \"" + type + "\""};
    text.type = joint.type;
    joint.d = e.contains("d") ? DhEntry(e["d"], w + ".d", &text.d, &m.has_names) : 0;
    joint.theta = e.contains("theta") ? DhEntry(e["theta"], w + ".theta", &text.theta, &m.has_names) : 0;
    joint.a = e.contains("a") ? DhEntry(e["a"], w + ".a", &text.a, &m.has_names) : 0;
    joint.alpha = e.contains("alpha") ? DhEntry(e["alpha"], w + ".alpha", &text.alpha, &m.has_names) : 0;
    m.chain.joints.push_back(joint);
    m.text.push_back(text);
  }
  if (j.contains("limits")) {
    const json& l = j["limits"];
    if (!l.is_array()) throw JsonError{"chain.limits must be an array of [lo, hi]"};
    for (size_t i = 0; i < l.size(); ++i) {
      const Eigen::VectorXd v = RequireVector(l[i], "chain.limits[" + std::to_string(i) + "]", 2);
      m.chain.limits.push_back({v[0], v[1]});
    }
  }
  if (j.contains("capsules")) {
    const Eigen::VectorXd r = RequireVector(j["capsules"], "chain.capsules", 0, 64);
    for (int i = 0; i < r.size(); ++i) m.chain.capsules.push_back({r[i]});
  }
  return m;
}

std::vector<int> ParseRows(const json& j) {
  static const char* kNames[6] = {"vx", "vy", "vz", "wx", "wy", "wz"};
  if (j.is_string()) {
    const std::string s = j.get<std::string>();
    if (s == "position") return {0, 1, 2};
    if (s == "pose") return {0, 1, 2, 3, 4, 5};
    if (s == "planar") return {0, 1};
    throw JsonError{"task must be \"position\", \"pose\", \"planar\" or a list of rows, got \"" + s + "\""};
  }
  if (!j.is_array() || j.empty() || j.size() > 6) throw JsonError{"rows must list 1..6 of vx vy vz wx wy wz"};
  std::vector<int> rows;
  for (const auto& e : j) {
    int k = -1;
    for (int i = 0; i < 6; ++i)
      if (e.is_string() && e.get<std::string>() == kNames[i]) k = i;
    if (k < 0) throw JsonError{"unknown twist row " + e.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + " (use vx vy vz wx wy wz)"};
    rows.push_back(k);
  }
  return rows;
}

json Header(const std::string& id, QueryStatus status, const std::string& message) {
  return {{"id", id}, {"status", std::string(ToString(status))}, {"message", message}};
}

}  // namespace

ArmChainMsg detail::ParseArmChain(const json& j) { return ParseChain(j); }

void detail::JsonCustom<ArmChainMsg>::Read(const json& j, ArmChainMsg& v, const std::string&) { v = ParseChain(j); }

json detail::JsonCustom<ArmChainMsg>::Write(const ArmChainMsg& v) {
  if (!v.preset.empty()) return v.preset;
  json dh = json::array();
  for (size_t i = 0; i < v.chain.joints.size(); ++i) {
    const auto& joint = v.chain.joints[i];
    json e = {{"joint", joint.type == geometry::JointType::kPrismatic ? "P" : "R"}, {"d", joint.d},
              {"theta", joint.theta}, {"a", joint.a}, {"alpha", joint.alpha}};
    if (i < v.text.size() && v.has_names) {  // keep parameter names (symbolic mode)
      const auto& t = v.text[i];
      for (auto [key, text] : {std::pair<const char*, const std::string*>{"d", &t.d}, {"theta", &t.theta},
                               {"a", &t.a}, {"alpha", &t.alpha}}) {
        char* end = nullptr;
        std::strtod(text->c_str(), &end);
        if (text->empty() || end == nullptr || *end != '\0') e[key] = *text;  // a parameter name
      }
    }
    dh.push_back(e);
  }
  json out = {{"dh", dh}};
  if (!v.chain.limits.empty()) {
    out["limits"] = json::array();
    for (const auto& [lo, hi] : v.chain.limits) out["limits"].push_back({detail::NumberToJson(lo), detail::NumberToJson(hi)});
  }
  if (!v.chain.capsules.empty()) {
    out["capsules"] = json::array();
    for (const auto& c : v.chain.capsules) out["capsules"].push_back(c.radius);
  }
  return out;
}

Status ParseStateTransferRequest(std::string_view text, StateTransferRequestMsg* out) {
  *out = {};
  return detail::ParseRequestObject(text, &out->id, [&](const json& j) {
    detail::CheckKeys(j, {"type", "id", "A", "B", "T", "Ad", "Bd", "x0", "xf", "steps", "metric_state", "metric_input",
                          "inverse"});
    if (j.contains("Ad") || j.contains("Bd")) {
      out->Ad = RequireMatrix(RequireField(j, "Ad"), "Ad");
      out->Bd = RequireMatrix(RequireField(j, "Bd"), "Bd");
    } else {
      out->A = RequireMatrix(RequireField(j, "A"), "A");
      out->B = RequireMatrix(RequireField(j, "B"), "B");
      out->T = RequireNumber(RequireField(j, "T"), "T");
    }
    out->x0 = RequireVector(RequireField(j, "x0"), "x0", 0, 1000);
    out->xf = RequireVector(RequireField(j, "xf"), "xf", 0, 1000);
    const double steps = RequireNumber(RequireField(j, "steps"), "steps");
    if (steps != std::floor(steps) || steps < 1 || steps > 1000) throw JsonError{"steps must be an integer in 1..1000"};
    out->steps = static_cast<int>(steps);
    if (j.contains("metric_state")) out->metric_state = RequireMatrix(j["metric_state"], "metric_state");
    if (j.contains("metric_input")) out->metric_input = RequireMatrix(j["metric_input"], "metric_input");
    if (j.contains("inverse")) out->inverse = j["inverse"].get<std::string>();
  });
}

// Calls f(object, "key[i]") for each object of the array j[key] (if present), after checking
// that the object has only `known` keys.
template <typename F>
void ForEachObject(const json& j, const char* key, std::initializer_list<std::string_view> known, F&& f) {
  if (!j.contains(key)) return;
  for (size_t i = 0; i < j[key].size(); ++i) {
    const json& o = j[key][i];
    const std::string w = std::string(key) + "[" + std::to_string(i) + "]";
    detail::CheckKeys(o, known, w);
    f(o, w);
  }
}

Status ParseNullSpaceStepRequest(std::string_view text, NullSpaceStepRequestMsg* out) {
  *out = {};
  return detail::ParseRequestObject(text, &out->id, [&](const json& j) {
    detail::CheckKeys(j, {"type", "id", "chain", "q", "task", "velocity", "target", "target_gain", "max_speed", "obstacles",
                          "skin", "spheres", "boxes", "craters", "octree", "moving_obstacles", "use_tracks",
                          "moving_horizon", "track_radius", "gains"});
    out->chain = ParseChain(RequireField(j, "chain"));
    out->q = RequireVector(RequireField(j, "q"), "q", 0, 64);
    const std::string task = j.value("task", std::string("position"));
    if (task == "position") out->task = planning::TaskKind::kPosition;
    else if (task == "pose") out->task = planning::TaskKind::kPose;
    else throw JsonError{"task must be \"position\" or \"pose\", got \"" + task + "\""};
    if (j.contains("velocity")) out->velocity = RequireVector(j["velocity"], "velocity", 0, 6);
    if (j.contains("target")) out->target = Vec3(j["target"], "target");
    if (j.contains("target_gain")) out->target_gain = RequireNumber(j["target_gain"], "target_gain");
    if (j.contains("max_speed")) out->max_speed = RequireNumber(j["max_speed"], "max_speed");
    ForEachObject(j, "obstacles", {"link", "point", "obstacle"}, [&](const json& o, const std::string& w) {
      planning::ObstaclePoint p;
      p.link = detail::RequireInt(RequireField(o, "link", w), w + ".link", -1000, 1000);
      p.p_0 = Vec3(RequireField(o, "point", w), w + ".point");
      p.obstacle_0 = Vec3(RequireField(o, "obstacle", w), w + ".obstacle");
      out->obstacles.push_back(p);
    });
    ForEachObject(j, "skin", {"link", "position", "normal", "range"}, [&](const json& o, const std::string& w) {
      planning::SkinReading s;
      s.link = detail::RequireInt(RequireField(o, "link", w), w + ".link", -1000, 1000);
      s.p_L = Vec3(RequireField(o, "position", w), w + ".position");
      s.n_L = Vec3(RequireField(o, "normal", w), w + ".normal");
      s.range = RequireNumber(RequireField(o, "range", w), w + ".range");
      out->skin.push_back(s);
    });
    ForEachObject(j, "spheres", {"center", "radius"}, [&](const json& o, const std::string& w) {
      out->spheres.push_back({Vec3(RequireField(o, "center", w), w + ".center"),
                              RequireNumber(RequireField(o, "radius", w), w + ".radius")});
    });
    ForEachObject(j, "boxes", {"center", "size"}, [&](const json& o, const std::string& w) {
      planning::BoxObstacle b;
      b.X_0B.translation() = Vec3(RequireField(o, "center", w), w + ".center");
      b.size = Vec3(RequireField(o, "size", w), w + ".size");
      out->boxes.push_back(b);
    });
    ForEachObject(j, "craters", {"polygon", "z_lo", "z_hi"}, [&](const json& o, const std::string& w) {
      NullSpaceStepRequestMsg::CraterColumn c;
      const json& poly = RequireField(o, "polygon", w);
      if (!poly.is_array() || poly.size() > 10000) throw JsonError{w + ".polygon must be an array of [x, y]"};
      for (size_t k = 0; k < poly.size(); ++k) {
        const Eigen::VectorXd v = RequireVector(poly[k], w + ".polygon[" + std::to_string(k) + "]", 2);
        c.polygon.emplace_back(v[0], v[1]);
      }
      if (o.contains("z_lo")) c.z_lo = RequireNumber(o["z_lo"], w + ".z_lo");
      if (o.contains("z_hi")) c.z_hi = RequireNumber(o["z_hi"], w + ".z_hi");
      out->craters.push_back(c);
    });
    if (j.contains("octree")) out->octree = j["octree"].get<std::string>();
    if (j.contains("moving_obstacles")) {
      if (auto st = ParseMovingObstacles(j["moving_obstacles"], &out->moving_obstacles); !st.ok()) throw JsonError{st.message()};
    }
    if (j.contains("use_tracks")) out->use_tracks = j["use_tracks"].get<bool>();
    if (j.contains("moving_horizon")) out->moving_horizon = RequireNumber(j["moving_horizon"], "moving_horizon");
    if (j.contains("track_radius")) out->track_radius = RequireNumber(j["track_radius"], "track_radius");
    if (j.contains("gains")) {
      const json& g = j["gains"];
      detail::CheckKeys(g, {"sensing_range", "threshold", "avoid_speed", "k_gain"}, "gains");
      if (g.contains("sensing_range")) out->gains.sensing_range = RequireNumber(g["sensing_range"], "gains.sensing_range");
      if (g.contains("threshold")) out->gains.threshold = RequireNumber(g["threshold"], "gains.threshold");
      if (g.contains("avoid_speed")) out->gains.avoid_speed = RequireNumber(g["avoid_speed"], "gains.avoid_speed");
      if (g.contains("k_gain")) out->gains.k_gain = RequireNumber(g["k_gain"], "gains.k_gain");
    }
  });
}

Status ParseWorkspaceMapRequest(std::string_view text, WorkspaceMapRequestMsg* out) {
  *out = {};
  return detail::ParseRequestObject(text, &out->id, [&](const json& j) {
    detail::CheckKeys(j, {"type", "id", "laser_tracker", "chain", "joints", "ranges", "cells", "q", "measure", "task",
                          "rows"});
    if (j.contains("laser_tracker")) {
      const json& lt = j["laser_tracker"];
      detail::CheckKeys(lt, {"b_i", "l"}, "laser_tracker");
      out->laser_tracker_bi = lt.contains("b_i") ? Vec3(lt["b_i"], "laser_tracker.b_i") : Eigen::Vector3d(1, 0, 1);
      if (lt.contains("l")) out->laser_length = RequireNumber(lt["l"], "laser_tracker.l");
      out->joint_i = 1;  // theta1, theta2 of q = [l, theta1, theta2]
      out->joint_j = 2;
      out->lo_i = -M_PI / 2, out->hi_i = M_PI / 2, out->lo_j = -M_PI / 4, out->hi_j = M_PI / 4;
    } else {
      out->chain = ParseChain(RequireField(j, "chain"));
    }
    if (j.contains("joints")) {
      const json& v = j["joints"];
      if (!v.is_array() || v.size() != 2) throw JsonError{"joints must have 2 entries"};
      out->joint_i = detail::RequireInt(v[0], "joints[0]", -1000, 1000);
      out->joint_j = detail::RequireInt(v[1], "joints[1]", -1000, 1000);
    }
    if (j.contains("ranges")) {
      const Eigen::MatrixXd r = RequireMatrix(j["ranges"], "ranges");
      if (r.rows() != 2 || r.cols() != 2) throw JsonError{"ranges must be [[lo_i, hi_i], [lo_j, hi_j]]"};
      out->lo_i = r(0, 0), out->hi_i = r(0, 1), out->lo_j = r(1, 0), out->hi_j = r(1, 1);
    }
    if (j.contains("cells")) {
      const Eigen::VectorXd c = RequireVector(j["cells"], "cells", 2);
      if (c[0] != std::floor(c[0]) || c[1] != std::floor(c[1]) || c.minCoeff() < 2 || c.maxCoeff() > 2000)
        throw JsonError{"cells must be two integers in 2..2000"};
      out->cells_i = static_cast<int>(c[0]);
      out->cells_j = static_cast<int>(c[1]);
    }
    if (j.contains("q")) out->q = RequireVector(j["q"], "q", 0, 64);
    if (j.contains("measure")) {
      auto m = geometry::ParseDexterityMeasure(j["measure"].get<std::string>());
      if (!m) throw JsonError{"measure must be \"condition\", \"manipulability\" or \"sigma_min\""};
      out->measure = *m;
    }
    if (j.contains("task")) out->rows = ParseRows(j["task"]);
    if (j.contains("rows")) out->rows = ParseRows(j["rows"]);
  });
}

std::string SingularityReplyToJson(const SingularityReplyMsg& r) {
  json j = Header(r.id, r.status, r.message);
  if (r.status != QueryStatus::kOk) return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
  if (r.numeric) {
    j["rank"] = r.rank;
    j["singular"] = r.singular;
    j["det_weighted"] = r.det_weighted;
    j["jacobian"] = detail::ToJson(r.jacobian);
  }
  j["minors"] = json::array();
  for (const auto& m : r.minors) {
    json e;
    e["rows"] = json::array();
    for (int row : m.rows) e["rows"].push_back(geometry::TwistRowName(row));
    if (r.numeric) {
      e["det"] = m.det;
      e["singular"] = m.singular;
    }
    if (!m.expr.empty()) e["expr"] = m.expr;
    j["minors"].push_back(e);
  }
  if (!r.surface.empty()) {
    j["surface"] = r.surface;
    j["det_weighted_expr"] = r.det_weighted_expr;
    j["jacobian_expr"] = r.jacobian_expr;
  }
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string WorkspaceMapReplyToJson(const WorkspaceMapReplyMsg& r) {
  json j = Header(r.id, r.status, r.message);
  if (r.status != QueryStatus::kOk) return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
  const auto& m = r.map;
  j["measure"] = geometry::ToString(m.spec.measure);
  j["joints"] = {m.spec.joint_i, m.spec.joint_j};
  j["ranges"] = {{m.spec.lo_i, m.spec.hi_i}, {m.spec.lo_j, m.spec.hi_j}};
  j["cells"] = {m.spec.cells_i, m.spec.cells_j};
  json values = json::array();
  double lo = INFINITY, hi = -INFINITY;
  for (int b = 0; b < m.value.rows(); ++b) {
    json row = json::array();
    for (int a = 0; a < m.value.cols(); ++a) {
      row.push_back(detail::NumberToJson(m.value(b, a)));
      if (std::isfinite(m.value(b, a))) lo = std::min(lo, m.value(b, a)), hi = std::max(hi, m.value(b, a));
    }
    values.push_back(row);
  }
  j["values"] = values;  // values[j][i]: row = second joint
  j["min"] = detail::NumberToJson(lo);
  j["max"] = detail::NumberToJson(hi);
  j["singular_cells"] = json::array();
  for (auto [a, b] : m.singular_cells) j["singular_cells"].push_back({a, b});
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace cairn::services
