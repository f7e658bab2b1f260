#include "cairn/services/json_codec.h"

#include "cairn/perception/bounded_file.h"
#include "detail/json_request.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

namespace cairn::services {
namespace {

using nlohmann::json;

bool ToNumber(const json& j, double* out) { return detail::JsonNumber(j, out); }

bool ToPoint(const json& j, geometry::Vec2* p, const std::string& what, std::string* error) {
  if (!j.is_array() || j.size() != 2 || !ToNumber(j[0], &p->x) || !ToNumber(j[1], &p->y)) {
    *error = what + " must be an array [x, y] of two numbers, got " + j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    if (error->size() > 300) error->resize(300);
    return false;
  }
  return true;
}

bool ToCraters(const json& j, std::vector<geometry::Ring>* out, std::string* error) {
  if (!j.is_array()) {
    *error = "craters must be an array of polygons";
    return false;
  }
  out->clear();
  out->reserve(j.size());
  for (size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_array()) {
      *error = "crater " + std::to_string(i) + " must be an array of [x, y] vertices";
      return false;
    }
    geometry::Ring ring;
    ring.reserve(j[i].size());
    for (size_t k = 0; k < j[i].size(); ++k) {
      geometry::Vec2 p;
      if (!ToPoint(j[i][k], &p, "crater " + std::to_string(i) + " vertex " + std::to_string(k),
                   error))
        return false;
      ring.push_back(p);
    }
    out->push_back(std::move(ring));
  }
  return true;
}

bool KnownKeys(const json& j, std::initializer_list<std::string_view> known, const std::string& where,
               std::string* error) {
  try {
    detail::CheckKeys(j, known, where);
    return true;
  } catch (const detail::JsonError& e) {
    *error = e.message;
    return false;
  }
}

json PointJson(geometry::Vec2 p) { return json::array({p.x, p.y}); }

bool Parse(std::string_view text, json* j, std::string* error) {
  if (!detail::ParseJsonDocument(text, j, error)) return false;
  if (!j->is_object()) {
    *error = "request must be a JSON object";
    return false;
  }
  return true;
}

}  // namespace

std::optional<std::string> RequestType(std::string_view text, std::string* error) {
  json j;
  if (!Parse(text, &j, error)) return std::nullopt;
  if (!j.contains("type") || !j["type"].is_string()) {
    *error = "request needs a string field \"type\" (e.g. \"path\")";
    return std::nullopt;
  }
  return j["type"].get<std::string>();
}

bool ParseMovingObstacles(const json& j, std::vector<MovingObstacleMsg>* out, std::string* error) {
  if (!j.is_array() || j.size() > 1000) {
    *error = "moving_obstacles must be an array of at most 1000 objects";
    return false;
  }
  for (size_t i = 0; i < j.size(); ++i) {
    const json& o = j[i];
    const std::string w = "moving_obstacles[" + std::to_string(i) + "]";
    if (!KnownKeys(o, {"id", "position", "velocity", "curvature", "radius"}, w, error)) return false;
    MovingObstacleMsg m;
    auto vec3 = [&](const char* name, Eigen::Vector3d* v, bool required) {
      if (!o.contains(name)) return !required;
      const json& a = o[name];
      if (!a.is_array() || a.size() != 3) return false;
      for (int k = 0; k < 3; ++k)
        if (!ToNumber(a[k], &(*v)[k])) return false;
      return true;
    };
    if (!o.is_object() || !vec3("position", &m.position, true) || !vec3("velocity", &m.velocity, false)) {
      *error = w + " needs \"position\": [x, y, z] and optionally \"velocity\": [vx, vy, vz]";
      return false;
    }
    if (o.contains("id") && o["id"].is_string()) m.id = o["id"].get<std::string>();
    if ((o.contains("curvature") && !ToNumber(o["curvature"], &m.curvature)) ||
        (o.contains("radius") && !ToNumber(o["radius"], &m.radius))) {
      *error = w + ": curvature and radius must be numbers";
      return false;
    }
    out->push_back(m);
  }
  return true;
}

bool ParsePathRequest(std::string_view text, PathRequestMsg* out, std::string* error) {
  json j;
  if (!Parse(text, &j, error)) return false;
  *out = PathRequestMsg{};
  if (j.contains("id")) {
    if (!j["id"].is_string()) {
      *error = "id must be a string";
      return false;
    }
    out->id = j["id"].get<std::string>();
  }
  if (!KnownKeys(j,
                 {"type", "id", "start", "goal", "robot_radius", "chord_tolerance", "craters", "moving_obstacles",
                  "use_tracks", "moving_horizon", "track_radius", "use_map", "map_z_min", "map_z_max", "map",
                  "deadline_ms", "planner", "time_limit", "seed", "simplify", "state_space",
                  "turning_radius", "start_yaw", "goal_yaw"},
                 "", error))
    return false;
  if (j.contains("type") && j["type"] != "path") {
    *error = "not a path request: type " + j["type"].dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    return false;
  }
  if (!j.contains("start") || !ToPoint(j["start"], &out->query.start, "start", error)) {
    if (error->empty()) *error = "missing start";
    if (!j.contains("start")) *error = "missing field start";
    return false;
  }
  if (!j.contains("goal") || !ToPoint(j["goal"], &out->query.goal, "goal", error)) {
    if (!j.contains("goal")) *error = "missing field goal";
    return false;
  }
  if (!j.contains("robot_radius") || !ToNumber(j["robot_radius"], &out->query.robot_radius)) {
    *error = "robot_radius must be a number";
    return false;
  }
  if (j.contains("chord_tolerance") &&
      !ToNumber(j["chord_tolerance"], &out->query.chord_tolerance)) {
    *error = "chord_tolerance must be a number";
    return false;
  }
  if (j.contains("craters")) {
    std::vector<geometry::Ring> craters;
    if (!ToCraters(j["craters"], &craters, error)) return false;
    out->craters = std::move(craters);
  }
  if (j.contains("moving_obstacles") &&
      !ParseMovingObstacles(j["moving_obstacles"], &out->moving_obstacles, error))
    return false;
  if (j.contains("use_tracks")) {
    if (!j["use_tracks"].is_boolean()) {
      *error = "use_tracks must be true or false";
      return false;
    }
    out->use_tracks = j["use_tracks"].get<bool>();
  }
  if (j.contains("moving_horizon") && !ToNumber(j["moving_horizon"], &out->moving_horizon)) {
    *error = "moving_horizon must be a number";
    return false;
  }
  if (j.contains("track_radius") && !ToNumber(j["track_radius"], &out->track_radius)) {
    *error = "track_radius must be a number";
    return false;
  }
  if (j.contains("use_map")) {
    if (!j["use_map"].is_boolean()) {
      *error = "use_map must be true or false";
      return false;
    }
    out->use_map = j["use_map"].get<bool>();
  }
  if (j.contains("map_z_min") && !ToNumber(j["map_z_min"], &out->map_z_min)) {
    *error = "map_z_min must be a number";
    return false;
  }
  if (j.contains("map_z_max") && !ToNumber(j["map_z_max"], &out->map_z_max)) {
    *error = "map_z_max must be a number";
    return false;
  }
  if (j.contains("map")) {
    if (!j["map"].is_string()) {
      *error = "map must be a file name";
      return false;
    }
    out->map = j["map"].get<std::string>();
  }
  if (j.contains("deadline_ms")) {
    double ms = 0;
    if (!ToNumber(j["deadline_ms"], &ms) || !(ms >= 1 && ms <= kMaxDeadlineMs) || ms != std::floor(ms)) {
      *error = "deadline_ms must be a whole number of milliseconds in [1, " + std::to_string(kMaxDeadlineMs) + "]";
      return false;
    }
    out->deadline_ms = static_cast<int>(ms);
  }
  if (j.contains("planner")) {
    if (!j["planner"].is_string()) {
      *error = "planner must be a planner name";
      return false;
    }
    out->planner = j["planner"].get<std::string>();
  }
  if (j.contains("time_limit") && !ToNumber(j["time_limit"], &out->time_limit)) {
    *error = "time_limit must be a number of seconds";
    return false;
  }
  if (j.contains("seed")) {
    double seed = 0;
    if (!ToNumber(j["seed"], &seed) || !(seed >= 1 && seed <= 4294967295.0) || seed != std::floor(seed)) {
      *error = "seed must be a whole number in [1, 4294967295]";
      return false;
    }
    out->seed = static_cast<unsigned>(seed);
  }
  if (j.contains("simplify")) {
    if (!j["simplify"].is_boolean()) {
      *error = "simplify must be true or false";
      return false;
    }
    out->simplify = j["simplify"].get<bool>();
  }
  if (j.contains("state_space")) {
    if (!j["state_space"].is_string()) {
      *error = "state_space must be \"R2\", \"dubins\" or \"reeds_shepp\"";
      return false;
    }
    out->state_space = j["state_space"].get<std::string>();
  }
  for (auto [name, field] : {std::pair<const char*, double*>{"turning_radius", &out->turning_radius},
                             {"start_yaw", &out->start_yaw}, {"goal_yaw", &out->goal_yaw}})
    if (j.contains(name) && !ToNumber(j[name], field)) {
      *error = std::string(name) + " must be a number";
      return false;
    }
  return true;
}

std::string PathRequestToJson(const PathRequestMsg& r) {
  json j;
  j["type"] = "path";
  j["id"] = r.id;
  j["start"] = PointJson(r.query.start);
  j["goal"] = PointJson(r.query.goal);
  j["robot_radius"] = r.query.robot_radius;
  j["chord_tolerance"] = r.query.chord_tolerance;
  if (r.craters) j["craters"] = json::parse(CratersToJson(*r.craters))["craters"];
  if (r.use_map) {
    j["use_map"] = true;
    j["map_z_min"] = r.map_z_min;
    j["map_z_max"] = r.map_z_max;
    if (!r.map.empty()) j["map"] = r.map;
  }
  if (r.deadline_ms > 0) j["deadline_ms"] = r.deadline_ms;
  if (r.planner != "visibility_graph") {
    j["planner"] = r.planner;
    j["time_limit"] = r.time_limit;
    j["seed"] = r.seed;
    j["simplify"] = r.simplify;
  }
  if (r.state_space != "R2") {
    j["state_space"] = r.state_space;
    j["turning_radius"] = r.turning_radius;
    j["start_yaw"] = r.start_yaw;
    j["goal_yaw"] = r.goal_yaw;
  }
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string PathReplyToJson(const PathReplyMsg& r, int indent) {
  json j;
  j["id"] = r.id;
  j["status"] = std::string(ToString(r.status));
  j["message"] = r.message;
  j["path"] = json::array();
  for (const auto& p : r.path) j["path"].push_back(PointJson(p));
  j["length"] = r.length;
  if (!r.planner.empty()) j["planner"] = r.planner;
  if (r.planning_time > 0) j["planning_time"] = r.planning_time;
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

bool ParsePathReply(std::string_view text, PathReplyMsg* out, std::string* error) {
  json j;
  if (!Parse(text, &j, error)) return false;
  try {
    out->id = j.at("id").get<std::string>();
    auto status = QueryStatusFromString(j.at("status").get<std::string>());
    if (!status) {
      *error = "unknown status " + j.at("status").dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
      return false;
    }
    out->status = *status;
    out->message = j.at("message").get<std::string>();
    out->path.clear();
    for (const auto& p : j.at("path")) out->path.push_back({p.at(0).get<double>(), p.at(1).get<double>()});
    out->length = j.at("length").get<double>();
    out->planner = j.value("planner", std::string());
    out->planning_time = j.value("planning_time", 0.0);
  } catch (const json::exception& e) {
    *error = std::string("bad path reply: ") + e.what();
    return false;
  }
  return true;
}

bool ParseCraters(std::string_view text, std::vector<geometry::Ring>* out, std::string* error) {
  json j;
  if (!Parse(text, &j, error)) return false;
  if (!j.contains("craters")) {
    *error = "crater file needs a field \"craters\"";
    return false;
  }
  return ToCraters(j["craters"], out, error);
}

std::string CratersToJson(const std::vector<geometry::Ring>& craters) {
  json arr = json::array();
  for (const auto& ring : craters) {
    json poly = json::array();
    for (const auto& p : ring) poly.push_back(PointJson(p));
    arr.push_back(std::move(poly));
  }
  json j;
  j["craters"] = std::move(arr);
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::optional<std::string> ReadFile(const std::string& path, std::string* error) {
  // Request documents are at most kMaxJsonBytes; a FIFO or device is refused, not read forever.
  return perception::ReadRegularFile(path, detail::kMaxJsonBytes, error);
}

}  // namespace cairn::services
