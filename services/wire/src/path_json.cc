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

Status ToPoint(const json& j, geometry::Vec2* p, const std::string& what) {
  if (!j.is_array() || j.size() != 2 || !ToNumber(j[0], &p->x) || !ToNumber(j[1], &p->y)) {
    std::string message = what + " must be an array [x, y] of two numbers, got " +
                          j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    if (message.size() > 300) message.resize(300);
    return Error{message};
  }
  return Status();
}

Status ToCraters(const json& j, std::vector<geometry::Ring>* out) {
  if (!j.is_array()) {
    return Error{"craters must be an array of polygons"};
  }
  out->clear();
  out->reserve(j.size());
  for (size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_array()) {
      return Error{"crater " + std::to_string(i) + " must be an array of [x, y] vertices"};
    }
    geometry::Ring ring;
    ring.reserve(j[i].size());
    for (size_t k = 0; k < j[i].size(); ++k) {
      geometry::Vec2 p;
      CAIRN_RETURN_IF_ERROR(ToPoint(j[i][k], &p, "crater " + std::to_string(i) + " vertex " + std::to_string(k)));
      ring.push_back(p);
    }
    out->push_back(std::move(ring));
  }
  return Status();
}

Status KnownKeys(const json& j, std::initializer_list<std::string_view> known, const std::string& where) {
  try {
    detail::CheckKeys(j, known, where);
    return Status();
  } catch (const detail::JsonError& e) {
    return Error{e.message};
  }
}

json PointJson(geometry::Vec2 p) { return json::array({p.x, p.y}); }

}  // namespace

Status ParseJsonDocument(std::string_view text, json* out) { return detail::ParseJsonDocument(text, out); }

namespace {

Status Parse(std::string_view text, json* j) {
  CAIRN_RETURN_IF_ERROR(detail::ParseJsonDocument(text, j));
  if (!j->is_object()) {
    return Error{"request must be a JSON object"};
  }
  return Status();
}

}  // namespace

Result<std::string> RequestType(std::string_view text) {
  json j;
  CAIRN_RETURN_IF_ERROR(Parse(text, &j));
  if (!j.contains("type") || !j["type"].is_string())
    return Error{"request needs a string field \"type\" (e.g. \"path\")"};
  return j["type"].get<std::string>();
}

Status ParseMovingObstacles(const json& j, std::vector<MovingObstacleMsg>* out) {
  if (!j.is_array() || j.size() > 1000) {
    return Error{"moving_obstacles must be an array of at most 1000 objects"};
  }
  for (size_t i = 0; i < j.size(); ++i) {
    const json& o = j[i];
    const std::string w = "moving_obstacles[" + std::to_string(i) + "]";
    CAIRN_RETURN_IF_ERROR(KnownKeys(o, {"id", "position", "velocity", "curvature", "radius"}, w));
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
      return Error{w + " needs \"position\": [x, y, z] and optionally \"velocity\": [vx, vy, vz]"};
    }
    if (o.contains("id") && o["id"].is_string()) m.id = o["id"].get<std::string>();
    if ((o.contains("curvature") && !ToNumber(o["curvature"], &m.curvature)) ||
        (o.contains("radius") && !ToNumber(o["radius"], &m.radius))) {
      return Error{w + ": curvature and radius must be numbers"};
    }
    out->push_back(m);
  }
  return Status();
}

void detail::JsonCustom<geometry::Vec2>::Read(const json& j, geometry::Vec2& v, const std::string& what) {
  if (auto st = ToPoint(j, &v, what); !st.ok()) throw detail::JsonError{st.message()};
}
json detail::JsonCustom<geometry::Vec2>::Write(const geometry::Vec2& v) {
  return json::array({detail::NumberToJson(v.x), detail::NumberToJson(v.y)});
}

void detail::JsonCustom<std::vector<geometry::Ring>>::Read(const json& j, std::vector<geometry::Ring>& v,
                                                          const std::string&) {
  if (auto st = ToCraters(j, &v); !st.ok()) throw detail::JsonError{st.message()};
}
json detail::JsonCustom<std::vector<geometry::Ring>>::Write(const std::vector<geometry::Ring>& v) {
  return json::parse(CratersToJson(v))["craters"];
}

void detail::JsonCustom<std::vector<MovingObstacleMsg>>::Read(const json& j, std::vector<MovingObstacleMsg>& v,
                                                             const std::string&) {
  v.clear();
  if (auto st = ParseMovingObstacles(j, &v); !st.ok()) throw detail::JsonError{st.message()};
}
json detail::JsonCustom<std::vector<MovingObstacleMsg>>::Write(const std::vector<MovingObstacleMsg>& v) {
  json a = json::array();
  for (const auto& m : v)
    a.push_back({{"id", m.id}, {"position", detail::WriteJsonValue(m.position)},
                 {"velocity", detail::WriteJsonValue(m.velocity)}, {"curvature", detail::NumberToJson(m.curvature)},
                 {"radius", detail::NumberToJson(m.radius)}});
  return a;
}

Status ParsePathReply(std::string_view text, PathReplyMsg* out) {
  json j;
  CAIRN_RETURN_IF_ERROR(Parse(text, &j));
  try {
    out->id = j.at("id").get<std::string>();
    auto status = QueryStatusFromString(j.at("status").get<std::string>());
    if (!status) {
      return Error{"unknown status " + j.at("status").dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)};
    }
    out->status = *status;
    out->message = j.at("message").get<std::string>();
    out->path.clear();
    for (const auto& p : j.at("path")) out->path.push_back({p.at(0).get<double>(), p.at(1).get<double>()});
    out->length = j.at("length").get<double>();
    out->planner = j.value("planner", std::string());
    out->planning_time = j.value("planning_time", 0.0);
  } catch (const json::exception& e) {
    return Error{std::string("bad path reply: ") + e.what()};
  }
  return Status();
}

Status ParseCraters(std::string_view text, std::vector<geometry::Ring>* out) {
  json j;
  CAIRN_RETURN_IF_ERROR(Parse(text, &j));
  if (!j.contains("craters")) {
    return Error{"crater file needs a field \"craters\""};
  }
  return ToCraters(j["craters"], out);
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
  auto text = perception::ReadRegularFile(path, detail::kMaxJsonBytes);
  if (!text) return text.error();
  return std::move(*text);
}

Result<std::vector<geometry::Ring>> ReadCraterFile(const std::string& path) {
  auto text = ReadFile(path);
  if (!text) return text.error();
  std::vector<geometry::Ring> craters;
  if (auto st = ParseCraters(*text, &craters); !st.ok()) return Error{path + ": " + st.message()};
  return craters;
}

}  // namespace cairn::services
