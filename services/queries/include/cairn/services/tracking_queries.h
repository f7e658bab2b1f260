#pragma once
// Moving-object query handlers (Allen, Timcenko, Yoshimi & Michelman 1991).
#include "cairn/services/arm_queries.h"
#include "cairn/services/query_context.h"
#include "cairn/services/tracking_messages.h"

namespace cairn::services {

ArcLengthReplyMsg HandleArcLength(const ArcLengthRequestMsg& request);
PredictReplyMsg HandlePredict(const PredictRequestMsg& request);
InterceptReplyMsg HandleIntercept(const InterceptRequestMsg& request);

inline ArcLengthReplyMsg Handle(const ArcLengthRequestMsg& r, const QueryContext&) { return HandleArcLength(r); }
inline PredictReplyMsg Handle(const PredictRequestMsg& r, const QueryContext&) { return HandlePredict(r); }
inline InterceptReplyMsg Handle(const InterceptRequestMsg& r, const QueryContext&) { return HandleIntercept(r); }

}  // namespace cairn::services
