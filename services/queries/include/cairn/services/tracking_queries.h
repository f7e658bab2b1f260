#pragma once
// Moving-object query handlers (Allen, Timcenko, Yoshimi & Michelman 1991).
#include "cairn/services/arm_queries.h"
#include "cairn/services/query_context.h"
#include "cairn/services/tracking_messages.h"

namespace cairn::services {

/// An arm's chain preset resolved into its DH table.
Status Normalize(InterceptRequestMsg* request, const QueryContext& context);

ArcLengthReplyMsg HandleArcLength(const ArcLengthRequestMsg& request);
PredictReplyMsg HandlePredict(const PredictRequestMsg& request);
/// A one-shot answer without a server's context: Answer<InterceptQuery> (normalised, validated, handled).
InterceptReplyMsg HandleIntercept(const InterceptRequestMsg& request);

inline ArcLengthReplyMsg Handle(const ArcLengthRequestMsg& r, const QueryContext&) { return HandleArcLength(r); }
inline PredictReplyMsg Handle(const PredictRequestMsg& r, const QueryContext&) { return HandlePredict(r); }

}  // namespace cairn::services
