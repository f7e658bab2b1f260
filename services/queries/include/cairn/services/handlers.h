#pragma once
// Every query's handler, declared from its CAIRN_QUERIES line:
//   Stem##ReplyMsg Handle(const Stem##RequestMsg& request, const QueryContext& context);
// A new query defines its Handle in its family's `<family>_queries.cc` and needs no declaration
// of its own. cairnd, `cairn query` and the tests call handlers through this header.
#include "cairn/services/arm_queries.h"
#include "cairn/services/ginv_queries.h"
#include "cairn/services/map_queries.h"
#include "cairn/services/path_queries.h"
#include "cairn/services/query_context.h"
#include "cairn/services/query_registry.h"
#include "cairn/services/stewart_queries.h"
#include "cairn/services/tracking_queries.h"

namespace cairn::services {

#define CAIRN_DECLARE_HANDLER(Trait, name, Stem) \
  Stem##ReplyMsg Handle(const Stem##RequestMsg& request, const QueryContext& context);
CAIRN_QUERIES(CAIRN_DECLARE_HANDLER)
#undef CAIRN_DECLARE_HANDLER

}  // namespace cairn::services
