#pragma once
#include <chrono>
// One handler per query type, shared by cairnd and `cairn query` so both give the same answer.
#include <functional>

#include "cairn/perception/map_footprints.h"
#include "cairn/services/path_messages.h"
#include "cairn/services/query_context.h"
#include "cairn/services/world.h"

namespace cairn::services {

/// Where `use_map` requests get their map obstacles: fills the footprints or says why not. cairnd
/// computes them under the map's shared lock, so planning itself never holds it.
using MapFootprintSource =
    std::function<Status(const perception::FootprintOptions&, std::vector<geometry::Ring>*)>;


/// Plans a validated request (Validate): every outcome is a status in the reply, which echoes
/// request.id. Without a `map_source`, a `use_map` request is answered INVALID_REQUEST.
/// Past `deadline` the reply is TIMEOUT (the graph build checks it; see VisibilityGraphOptions).
PathReplyMsg HandlePath(const PathRequestMsg& request, const World& world,
                        const MapFootprintSource& map_source = nullptr,
                        std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max());

/// The embedded source: the map file named in the request (`"map"`).
MapFootprintSource MapFileFootprints(const std::string& path);

/// The registry's entry: the live map of `context.map` when there is one, else the request's
/// map file if the context allows client files.
PathReplyMsg Handle(const PathRequestMsg& request, const QueryContext& context);

}  // namespace cairn::services
