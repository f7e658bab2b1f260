#pragma once
// The map_query and map handlers (docs/world_model.md, docs/queries.md).
#include "cairn/perception/world_model.h"
#include "cairn/services/map_messages.h"
#include "cairn/services/query_context.h"

namespace cairn::services {

/// `request.map` resolved under the context's file policy (when the context has no live map).
Status Normalize(MapQueryRequestMsg* request, const QueryContext& context);

/// A validated request on `map`.
MapQueryReplyMsg HandleMapQuery(const MapQueryRequestMsg& request, const perception::WorldModel& map);
/// A validated request on the map file it names (loaded first).
MapQueryReplyMsg HandleMapQueryFile(const MapQueryRequestMsg& request);
/// Declared by handlers.h: cairnd's live map (with its sequence number) when the context has one,
/// else request.map (resolved by Normalize).
MapQueryReplyMsg Handle(const MapQueryRequestMsg& request, const QueryContext& context);

/// `map`: `request.map` resolved as map_query's is.
Status Normalize(MapRequestMsg* request, const QueryContext& context);
/// `map` on `map`: its binary stream (the reply's seq is the caller's to set).
MapReplyMsg HandleMap(const MapRequestMsg& request, const perception::WorldModel& map);

}  // namespace cairn::services
