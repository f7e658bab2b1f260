#pragma once
// The map_query handler (docs/world_model.md).
#include "cairn/perception/world_model.h"
#include "cairn/services/map_messages.h"
#include "cairn/services/query_context.h"

namespace cairn::services {

MapQueryReplyMsg HandleMapQuery(const MapQueryRequestMsg& request, const perception::WorldModel& map);
/// Embedded form: loads request.map first.
MapQueryReplyMsg HandleMapQueryFile(const MapQueryRequestMsg& request);
/// cairnd's live map (with its sequence number) when the context has one, else request.map under
/// the context's file policy.
MapQueryReplyMsg Handle(const MapQueryRequestMsg& request, const QueryContext& context);

}  // namespace cairn::services
