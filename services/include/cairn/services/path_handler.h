#pragma once
// One handler per query type, shared by cairnd and `cairn query` so both give the same answer.
#include "cairn/services/messages.h"
#include "cairn/services/world.h"

namespace cairn::services {

/// Never throws for bad input: every outcome is a status in the reply, which echoes request.id.
PathReplyMsg HandlePath(const PathRequestMsg& request, World& world);

}  // namespace cairn::services
