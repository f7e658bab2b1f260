#include <cmath>
#include <nlohmann/json.hpp>

#include "cairn/services/map_messages.h"
#include "detail/json_request.h"

namespace cairn::services {
namespace {

using nlohmann::json;

MapQueryReplyMsg Invalid(const std::string& id, const std::string& m) {
  MapQueryReplyMsg r;
  r.id = id;
  r.message = m;
  return r;
}

json V3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

MapQueryReplyMsg HandleMapQuery(const MapQueryRequestMsg& r, const perception::WorldModel& map) {
  MapQueryReplyMsg out;
  out.id = r.id;
  for (const Eigen::Vector3d* v : {&r.point, &r.direction, &r.min, &r.max})
    if (!v->allFinite()) return Invalid(r.id, "query coordinates must be finite");
  if (!std::isfinite(r.z) || !std::isfinite(r.max_range)) return Invalid(r.id, "z and max_range must be finite");
  if (r.kind == "occupancy") {
    double p = 0.5;
    out.occupancy = static_cast<int>(map.At(r.point, &p));
    out.probability = p;
    out.message = out.occupancy < 0 ? "unknown" : out.occupancy ? "occupied" : "free";
  } else if (r.kind == "raycast") {
    if (!(r.direction.norm() > 0)) return Invalid(r.id, "raycast direction must be non-zero");
    if (!(r.max_range > 0) || r.max_range > 1e4) return Invalid(r.id, "raycast max_range must be in (0, 1e4] m");
    if (auto hit = map.CastRay(r.point, r.direction.normalized(), r.max_range)) {
      out.hit = true;
      out.hit_point = *hit;
      out.message = "hit an occupied voxel";
    } else {
      out.message = "no occupied voxel within max_range";
    }
  } else if (r.kind == "box") {
    if (!(r.min.array() <= r.max.array()).all()) return Invalid(r.id, "box needs min <= max");
    if (((r.max - r.min) / map.resolution()).prod() > 1e9) return Invalid(r.id, "box is larger than 1e9 voxels");
    out.voxels = map.OccupiedInBox(r.min, r.max, 1000000);
    out.message = std::to_string(out.voxels.size()) + " occupied voxels";
  } else if (r.kind == "slice") {
    if (!(r.min.head<2>().array() < r.max.head<2>().array()).all()) return Invalid(r.id, "slice needs min.xy < max.xy");
    if (((r.max - r.min).head<2>() / map.resolution()).prod() > 4e7) return Invalid(r.id, "slice larger than 4e7 cells");
    out.grid = map.Slice(r.z, r.min.x(), r.min.y(), r.max.x(), r.max.y());
    out.message = std::to_string(out.grid.width) + " x " + std::to_string(out.grid.height) + " occupancy grid";
  } else if (r.kind == "stats") {
    out.message = "map statistics";
  } else {
    return Invalid(r.id, "kind must be occupancy, raycast, box, slice or stats, got \"" + r.kind + "\"");
  }
  out.stats = map.Stats();
  out.status = QueryStatus::kOk;
  return out;
}

MapQueryReplyMsg HandleMapQueryFile(const MapQueryRequestMsg& r) {
  if (r.map.empty()) return Invalid(r.id, "embedded map_query needs \"map\": a .bt or .ot file (or use --server)");
  std::string error;
  auto map = perception::WorldModel::Read(r.map, &error);
  if (!map) return Invalid(r.id, error);
  return HandleMapQuery(r, *map);
}

bool ParseMapQueryRequest(std::string_view text, MapQueryRequestMsg* out, std::string* error) {
  *out = {};
  return detail::ParseRequestObject(text, &out->id, error, [&](const json& j) {
    detail::CheckKeys(j, {"type", "id", "kind", "map", "point", "direction", "max_range", "min", "max", "z"});
    out->kind = detail::RequireField(j, "kind").get<std::string>();
    if (j.contains("map")) out->map = j["map"].get<std::string>();
    if (j.contains("point")) out->point = detail::RequireVector(j["point"], "point", 3);
    if (j.contains("direction")) out->direction = detail::RequireVector(j["direction"], "direction", 3);
    if (j.contains("max_range")) out->max_range = detail::RequireNumber(j["max_range"], "max_range");
    if (j.contains("min")) out->min = detail::RequireVector(j["min"], "min", 3);
    if (j.contains("max")) out->max = detail::RequireVector(j["max"], "max", 3);
    if (j.contains("z")) out->z = detail::RequireNumber(j["z"], "z");
  });
}

std::string MapQueryReplyToJson(const MapQueryReplyMsg& r) {
  json j = {{"id", r.id}, {"status", std::string(ToString(r.status))}, {"message", r.message}};
  if (r.status != QueryStatus::kOk) return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
  j["occupancy"] = r.occupancy;
  j["probability"] = r.probability;
  j["hit"] = r.hit;
  if (r.hit) j["hit_point"] = V3(r.hit_point);
  if (!r.voxels.empty()) {
    j["voxels"] = json::array();
    for (const auto& v : r.voxels) j["voxels"].push_back(V3(v));
  }
  if (r.grid.width > 0) {
    j["grid"] = {{"x0", r.grid.x0}, {"y0", r.grid.y0}, {"resolution", r.grid.resolution},
                 {"width", r.grid.width}, {"height", r.grid.height}, {"data", r.grid.data}};
  }
  j["stats"] = {{"resolution", r.stats.resolution}, {"nodes", r.stats.nodes}, {"leaves", r.stats.leaves},
                {"occupied_leaves", r.stats.occupied_leaves}, {"free_leaves", r.stats.free_leaves},
                {"memory_bytes", r.stats.memory_bytes}, {"min", V3(r.stats.min)}, {"max", V3(r.stats.max)},
                {"craters", r.stats.craters}};
  j["seq"] = r.seq;
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace cairn::services
