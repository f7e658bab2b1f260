#pragma once
// Moving-object query handlers (Allen, Timcenko, Yoshimi & Michelman 1991).
#include "cairn/services/arm_queries.h"
#include "cairn/services/query_context.h"
#include "cairn/services/tracking_messages.h"

namespace cairn::services {

/// The requests' rules across fields, checked once before the handlers (ValidateRequest,
/// handlers.h): positive moments with s2 >= s1; the filter's attenuation and transition; the
/// interception horizon and, without an arm, the robot's position and speed (an arm's own rules
/// are checked with its chain, which the handler resolves first).
Status Validate(const ArcLengthRequestMsg& request, const QueryContext&);
Status Validate(const PredictRequestMsg& request, const QueryContext&);
/// An arm's chain preset resolved into its DH table.
Status Normalize(InterceptRequestMsg* request, const QueryContext& context);
Status Validate(const InterceptRequestMsg& request, const QueryContext&);

ArcLengthReplyMsg HandleArcLength(const ArcLengthRequestMsg& request);
PredictReplyMsg HandlePredict(const PredictRequestMsg& request);
/// A one-shot answer without a server's context: Answer<InterceptQuery> (normalised, validated, handled).
InterceptReplyMsg HandleIntercept(const InterceptRequestMsg& request);

inline ArcLengthReplyMsg Handle(const ArcLengthRequestMsg& r, const QueryContext&) { return HandleArcLength(r); }
inline PredictReplyMsg Handle(const PredictRequestMsg& r, const QueryContext&) { return HandlePredict(r); }

}  // namespace cairn::services
