#pragma once
// Stewart-platform query handlers (Masory et al. 1A/3, Griffis & Duffy 1A/2, Masory, Wang &
// Zhuang 2C/2). Never throw for bad input: every outcome is a status in the reply.
#include "cairn/services/query_context.h"
#include "cairn/services/stewart_messages.h"

namespace cairn::services {

/// The requests' rules across fields, checked once before the handlers (ValidateRequest,
/// handlers.h): a valid platform, then each query's own (exactly one of pose and trajectory; six
/// positive leg lengths; 7-10000 measurements, a known method within its work budget; a finite
/// orientation, resolution and box). The handlers below plan what passed.
Status Validate(const StewartCheckRequestMsg& request, const QueryContext&);
Status Validate(const StewartFkRequestMsg& request, const QueryContext&);
Status Validate(const StewartCalibrateRequestMsg& request, const QueryContext&);
Status Validate(const StewartWorkspaceRequestMsg& request, const QueryContext&);

StewartCheckReplyMsg HandleStewartCheck(const StewartCheckRequestMsg& request);
StewartCalibrateReplyMsg HandleStewartCalibrate(const StewartCalibrateRequestMsg& request);
StewartWorkspaceReplyMsg HandleStewartWorkspace(const StewartWorkspaceRequestMsg& request);
StewartFkReplyMsg HandleStewartFk(const StewartFkRequestMsg& request);

inline StewartCheckReplyMsg Handle(const StewartCheckRequestMsg& r, const QueryContext&) { return HandleStewartCheck(r); }
inline StewartCalibrateReplyMsg Handle(const StewartCalibrateRequestMsg& r, const QueryContext&) {
  return HandleStewartCalibrate(r);
}
inline StewartWorkspaceReplyMsg Handle(const StewartWorkspaceRequestMsg& r, const QueryContext&) {
  return HandleStewartWorkspace(r);
}
inline StewartFkReplyMsg Handle(const StewartFkRequestMsg& r, const QueryContext&) { return HandleStewartFk(r); }

}  // namespace cairn::services
