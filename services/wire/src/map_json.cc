// JSON form of the map_query query (docs/queries.md).
#include <cmath>
#include <nlohmann/json.hpp>

#include "cairn/services/map_messages.h"
#include "detail/json_request.h"

namespace cairn::services {
namespace {

using nlohmann::json;

json V3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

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
