#include "cairn/services/sharded_map_query.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cairn::services {

std::vector<int> ShardsFor(const RegionTable& table, const MapQueryRequestMsg& r) {
  std::vector<int> out;
  if (r.kind == "occupancy") {
    out = {std::max(0, table.OwnerOfPoint(r.point))};
  } else if (r.kind == "box") {
    out = table.OwnersOfBox(r.min, r.max);
  } else if (r.kind == "slice") {
    out = table.OwnersOfBox({r.min.x(), r.min.y(), r.z}, {r.max.x(), r.max.y(), r.z});
  } else if (r.kind == "raycast" && r.direction.allFinite() && r.direction.norm() > 0 && std::isfinite(r.max_range)) {
    const double range = std::clamp(r.max_range, 0.0, 1e6);
    const Eigen::Vector3d end = r.point + range * r.direction.normalized();
    out = table.OwnersOfBox(r.point.cwiseMin(end), r.point.cwiseMax(end));
  }
  if (out.empty())  // stats, and requests a shard will refuse (it names the problem)
    for (size_t i = 0; i < table.regions().size(); ++i) out.push_back(static_cast<int>(i));
  return out;
}

MapQueryReplyMsg MergeShardReplies(const RegionTable& table, const MapQueryRequestMsg& request,
                                   const std::vector<std::pair<int, MapQueryReplyMsg>>& replies) {
  MapQueryReplyMsg out;
  out.id = request.id;
  if (replies.empty()) {
    out.status = QueryStatus::kInternalError;
    out.message = "no shard answered";
    return out;
  }
  for (const auto& [region, reply] : replies)
    if (reply.status != QueryStatus::kOk) {
      out = reply;
      out.id = request.id;
      out.message = "shard " + table.regions()[static_cast<size_t>(region)].name + ": " + reply.message;
      return out;
    }
  // A shard's reply is checked against its own dimensions before any of it is used: a grid
  // whose cells do not match width x height (a truncated or hostile reply) is an error, never
  // an index past the end.
  for (const auto& [region, reply] : replies) {
    const auto& g = reply.grid;
    const bool sized = g.width >= 0 && g.height >= 0 &&
                       g.data.size() == static_cast<size_t>(g.width) * static_cast<size_t>(g.height);
    if (request.kind == "slice" && !sized) {
      out.status = QueryStatus::kInternalError;
      out.message = "shard " + table.regions()[static_cast<size_t>(region)].name + " sent a " + std::to_string(g.width) +
                    " x " + std::to_string(g.height) + " grid with " + std::to_string(g.data.size()) + " cells";
      return out;
    }
  }
  out = replies.front().second;
  out.id = request.id;
  for (const auto& [region, reply] : replies) out.seq = std::max(out.seq, reply.seq);
  if (request.kind == "box") {
    out.voxels.clear();
    bool truncated = false;
    for (const auto& [region, reply] : replies) {
      out.voxels.insert(out.voxels.end(), reply.voxels.begin(), reply.voxels.end());
      truncated = truncated || reply.voxels.size() >= kMaxBoxVoxels;
    }
    truncated = truncated || out.voxels.size() > kMaxBoxVoxels;
    if (out.voxels.size() > kMaxBoxVoxels) out.voxels.resize(kMaxBoxVoxels);
    out.message = std::to_string(out.voxels.size()) + " occupied voxels from " + std::to_string(replies.size()) + " shard(s)";
    if (truncated) out.message += " (truncated: the box holds more than " + std::to_string(kMaxBoxVoxels) + "; shrink it)";
  } else if (request.kind == "slice") {
    auto& g = out.grid;
    for (const auto& [region, reply] : replies) {
      const auto& h = reply.grid;
      if (h.width != g.width || h.height != g.height || h.x0 != g.x0 || h.y0 != g.y0 || h.resolution != g.resolution) {
        MapQueryReplyMsg bad;
        bad.id = request.id;
        bad.status = QueryStatus::kInternalError;
        bad.message = "shard " + table.regions()[static_cast<size_t>(region)].name + "'s " + std::to_string(h.width) +
                      " x " + std::to_string(h.height) + " grid does not line up with the first shard's " +
                      std::to_string(g.width) + " x " + std::to_string(g.height) + " (different resolutions?)";
        return bad;
      }
      for (int j = 0; j < g.height; ++j)
        for (int i = 0; i < g.width; ++i) {
          const Eigen::Vector3d c(g.x0 + (i + 0.5) * g.resolution, g.y0 + (j + 0.5) * g.resolution, request.z);
          if (table.OwnerOfPoint(c) == region) g.data[static_cast<size_t>(j) * g.width + i] = h.data[static_cast<size_t>(j) * g.width + i];
        }
    }
  } else if (request.kind == "raycast") {
    double best = std::numeric_limits<double>::infinity();
    out.hit = false;
    for (const auto& [region, reply] : replies)
      if (reply.hit && (reply.hit_point - request.point).norm() < best) {
        best = (reply.hit_point - request.point).norm();
        out.hit = true;
        out.hit_point = reply.hit_point;
      }
  } else if (request.kind == "stats") {
    auto& s = out.stats;
    bool have_bounds = s.leaves > 0;
    for (size_t k = 1; k < replies.size(); ++k) {
      const auto& t = replies[k].second.stats;
      s.nodes += t.nodes;
      s.leaves += t.leaves;
      s.occupied_leaves += t.occupied_leaves;
      s.free_leaves += t.free_leaves;
      s.memory_bytes += t.memory_bytes;
      if (t.leaves == 0) continue;
      s.min = have_bounds ? s.min.cwiseMin(t.min) : t.min;
      s.max = have_bounds ? s.max.cwiseMax(t.max) : t.max;
      have_bounds = true;
    }
  }
  return out;
}

}  // namespace cairn::services
