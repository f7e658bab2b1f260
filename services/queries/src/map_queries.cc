// The map_query handler (occupancy, ray casts, boxes, slices and statistics of an OctoMap) and
// the map handler (the whole map as one binary stream).
#include "cairn/services/map_queries.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "cairn/services/map_service.h"
#include "cairn/services/query_registry.h"

namespace cairn::services {
namespace {

MapQueryReplyMsg Invalid(const std::string& id, const std::string& m) {
  MapQueryReplyMsg r;
  r.id = id;
  r.message = m;
  return r;
}

bool KnownKind(const std::string& kind) {
  return kind == "occupancy" || kind == "raycast" || kind == "box" || kind == "slice" || kind == "stats";
}

// A request's map file resolved under the context's file policy, unless the live map answers or
// no file is named (Validate says so).
Status NormalizeMapFile(std::string* map, const QueryContext& context) {
  if (context.map || map->empty()) return Status();
  auto path = ResolveMapFile(context, *map);
  if (!path) return Error{"map: " + path.message()};
  *map = *path;
  return Status();
}

Status NeedsAMap(const std::string& query, const std::string& map, const QueryContext& context) {
  if (context.map || !map.empty()) return Status();
  return Error{context.open_client_files ? "embedded " + query + " needs \"map\": a .bt or .ot file (or use --server)"
                                         : "this cairnd keeps no world map (started with --no-map)"};
}

}  // namespace

Status Normalize(MapQueryRequestMsg* r, const QueryContext& context) { return NormalizeMapFile(&r->map, context); }

// The request's own rules (finite coordinates, a known kind, its ray or box or slice well formed)
// and a map to ask: the context's, or a named file. Rules that need the map's resolution (a box
// or slice too large for it) are the handler's answer.
Status Validate(const MapQueryRequestMsg& r, const QueryContext& context) {
  for (const Eigen::Vector3d* v : {&r.point, &r.direction, &r.min, &r.max})
    if (!v->allFinite()) return Error{"query coordinates must be finite"};
  if (!std::isfinite(r.z) || !std::isfinite(r.max_range)) return Error{"z and max_range must be finite"};
  if (!KnownKind(r.kind)) return Error{"kind must be occupancy, raycast, box, slice or stats, got \"" + r.kind + "\""};
  if (r.kind == "raycast") {
    if (!(r.direction.norm() > 0)) return Error{"raycast direction must be non-zero"};
    if (!(r.max_range > 0) || r.max_range > 1e4) return Error{"raycast max_range must be in (0, 1e4] m"};
  }
  if (r.kind == "box" && !(r.min.array() <= r.max.array()).all()) return Error{"box needs min <= max"};
  if (r.kind == "slice" && !(r.min.head<2>().array() < r.max.head<2>().array()).all())
    return Error{"slice needs min.xy < max.xy"};
  return NeedsAMap("map_query", r.map, context);
}

MapQueryReplyMsg HandleMapQuery(const MapQueryRequestMsg& r, const perception::WorldModel& map) {
  MapQueryReplyMsg out;
  out.id = r.id;
  out.kind = r.kind;
  assert(KnownKind(r.kind) && "HandleMapQuery takes a validated request (Answer<Q>)");
  if (r.kind == "occupancy") {
    double p = 0.5;
    out.occupancy = static_cast<int>(map.At(r.point, &p));
    out.probability = p;
    out.message = out.occupancy < 0 ? "unknown" : out.occupancy ? "occupied" : "free";
  } else if (r.kind == "raycast") {
    if (auto hit = map.CastRay(r.point, r.direction.normalized(), r.max_range)) {
      out.hit = true;
      out.hit_point = *hit;
      out.message = "hit an occupied voxel";
    } else {
      out.message = "no occupied voxel within max_range";
    }
  } else if (r.kind == "box") {
    if (((r.max - r.min) / map.resolution()).prod() > 1e9) return Invalid(r.id, "box is larger than 1e9 voxels");
    out.voxels = map.OccupiedInBox(r.min, r.max, kMaxBoxVoxels + 1);
    out.message = std::to_string(std::min(out.voxels.size(), kMaxBoxVoxels)) + " occupied voxels";
    if (out.voxels.size() > kMaxBoxVoxels) {
      out.voxels.resize(kMaxBoxVoxels);
      out.message += " (truncated: the box holds more than " + std::to_string(kMaxBoxVoxels) + "; shrink it)";
    }
  } else if (r.kind == "slice") {
    // One byte per cell on the wire and about three in JSON: 4e6 cells is a 2000 x 2000 picture.
    const double cells = ((r.max - r.min).head<2>() / map.resolution()).prod();
    auto too_large = [&](double n) {
      return Invalid(r.id, "slice of " + geometry::FullPrecision(n) + " cells is larger than " +
                               std::to_string(kMaxSliceCells) + " cells (2000 x 2000 at " +
                               geometry::FullPrecision(map.resolution()) + " m); shrink min/max");
    };
    if (!(cells <= static_cast<double>(kMaxSliceCells))) return too_large(cells);
    out.grid = map.Slice(r.z, r.min.x(), r.min.y(), r.max.x(), r.max.y());
    // The grid's cells are whole voxels, so the edges may round outwards past the estimate.
    if (out.grid.data.size() > kMaxSliceCells) return too_large(static_cast<double>(out.grid.data.size()));
    out.message = std::to_string(out.grid.width) + " x " + std::to_string(out.grid.height) + " occupancy grid";
  } else {  // stats
    out.message = "map statistics";
    // Only here: counting the tree (with the crater columns composed in) walks every node, which
    // would make each occupancy probe cost as much as the whole map.
    out.stats = map.Stats();
  }
  out.stats.resolution = map.resolution();
  out.status = QueryStatus::kOk;
  return out;
}

MapQueryReplyMsg HandleMapQueryFile(const MapQueryRequestMsg& r) {
  auto map = perception::WorldModel::Read(r.map);
  if (!map) return Invalid(r.id, map.message());
  return HandleMapQuery(r, *map);
}

MapQueryReplyMsg Handle(const MapQueryRequestMsg& request, const QueryContext& context) {
  if (context.map) {
    MapQueryReplyMsg reply =
        context.map->Read([&](const perception::WorldModel& m) { return HandleMapQuery(request, m); });
    reply.seq = context.map->last_seq();
    if (reply.kind == "stats" && reply.status == QueryStatus::kOk) reply.ingest = context.map->ingest_counts();
    if (context.map->sharded()) {
      // A shard answers for its own tiles only (docs/scale.md): the client merges the shards'
      // answers, and the crater columns every shard keeps must not come back twice.
      auto& v = reply.voxels;
      v.erase(std::remove_if(v.begin(), v.end(), [&](const Eigen::Vector3d& p) { return !context.map->Owns(p); }),
              v.end());
      auto& g = reply.grid;
      for (int j = 0; j < g.height; ++j)
        for (int i = 0; i < g.width; ++i)
          if (!context.map->Owns({g.x0 + (i + 0.5) * g.resolution, g.y0 + (j + 0.5) * g.resolution, request.z}))
            g.data[static_cast<size_t>(j) * g.width + i] = -1;
    }
    return reply;
  }
  return HandleMapQueryFile(request);  // Normalize resolved request.map under the file policy
}

Status Normalize(MapRequestMsg* r, const QueryContext& context) { return NormalizeMapFile(&r->map, context); }

Status Validate(const MapRequestMsg& r, const QueryContext& context) { return NeedsAMap("map", r.map, context); }

MapReplyMsg HandleMap(const MapRequestMsg& r, const perception::WorldModel& map) {
  MapReplyMsg out;
  out.id = r.id;
  out.tree_id = "OcTree";
  out.resolution = map.resolution();
  out.binary = true;
  out.data.bytes = map.BinaryBytes();
  out.status = QueryStatus::kOk;
  out.message = "binary OctoMap stream (maximum likelihood), " + std::to_string(out.data.bytes.size()) + " bytes";
  return out;
}

MapReplyMsg Handle(const MapRequestMsg& request, const QueryContext& context) {
  if (context.map) {
    MapReplyMsg reply = context.map->Read([&](const perception::WorldModel& m) { return HandleMap(request, m); });
    reply.seq = context.map->last_seq();
    return reply;
  }
  auto map = perception::WorldModel::Read(request.map);  // resolved by Normalize
  if (!map) return StatusReply<MapSnapshotQuery>(request.id, QueryStatus::kInvalidRequest, map.message());
  return HandleMap(request, *map);
}

}  // namespace cairn::services
