#include "cairn/services/json_codec.h"

#include "cairn/perception/bounded_file.h"
#include "detail/json_custom.h"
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

Result<std::string> RequestType(std::string_view text) {
  json j;
  std::string error;
  if (!Parse(text, &j, &error)) return Error{error};
  if (!j.contains("type") || !j["type"].is_string())
    return Error{"request needs a string field \"type\" (e.g. \"path\")"};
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

void detail::JsonCustom<geometry::Vec2>::Read(const json& j, geometry::Vec2& v, const std::string& what) {
  std::string error;
  if (!ToPoint(j, &v, what, &error)) throw detail::JsonError{error};
}
json detail::JsonCustom<geometry::Vec2>::Write(const geometry::Vec2& v) {
  return json::array({detail::NumberToJson(v.x), detail::NumberToJson(v.y)});
}

void detail::JsonCustom<std::vector<geometry::Ring>>::Read(const json& j, std::vector<geometry::Ring>& v,
                                                          const std::string&) {
  std::string error;
  if (!ToCraters(j, &v, &error)) throw detail::JsonError{error};
}
json detail::JsonCustom<std::vector<geometry::Ring>>::Write(const std::vector<geometry::Ring>& v) {
  return json::parse(CratersToJson(v))["craters"];
}

void detail::JsonCustom<std::vector<MovingObstacleMsg>>::Read(const json& j, std::vector<MovingObstacleMsg>& v,
                                                             const std::string&) {
  std::string error;
  v.clear();
  if (!ParseMovingObstacles(j, &v, &error)) throw detail::JsonError{error};
}
json detail::JsonCustom<std::vector<MovingObstacleMsg>>::Write(const std::vector<MovingObstacleMsg>& v) {
  json a = json::array();
  for (const auto& m : v)
    a.push_back({{"id", m.id}, {"position", detail::WriteJsonValue(m.position)},
                 {"velocity", detail::WriteJsonValue(m.velocity)}, {"curvature", detail::NumberToJson(m.curvature)},
                 {"radius", detail::NumberToJson(m.radius)}});
  return a;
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

Result<std::string> ReadFile(const std::string& path) {
  // Request documents are at most kMaxJsonBytes; a FIFO or device is refused, not read forever.
  std::string error;
  auto text = perception::ReadRegularFile(path, detail::kMaxJsonBytes, &error);
  if (!text) return Error{error};
  return std::move(*text);
}

Result<std::vector<geometry::Ring>> ReadCraterFile(const std::string& path) {
  auto text = ReadFile(path);
  if (!text) return Error{text.message()};
  std::vector<geometry::Ring> craters;
  std::string error;
  if (!ParseCraters(*text, &craters, &error)) return Error{path + ": " + error};
  return craters;
}

}  // namespace cairn::services
