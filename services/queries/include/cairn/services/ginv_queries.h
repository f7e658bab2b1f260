#pragma once
// The ginv handler: Moore-Penrose or weighted generalized inverse (Doty 1B/1, 2B/1).
#include "cairn/services/ginv_messages.h"
#include "cairn/services/query_context.h"

namespace cairn::services {

GinvReplyMsg HandleGinv(const GinvRequestMsg& request);
inline GinvReplyMsg Handle(const GinvRequestMsg& r, const QueryContext&) { return HandleGinv(r); }

}  // namespace cairn::services
