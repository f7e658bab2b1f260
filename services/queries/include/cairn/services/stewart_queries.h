#pragma once
// Stewart-platform query handlers (Masory et al. 1A/3, Griffis & Duffy 1A/2, Masory, Wang &
// Zhuang 2C/2). Never throw for bad input: every outcome is a status in the reply.
#include "cairn/services/query_context.h"
#include "cairn/services/stewart_messages.h"

namespace cairn::services {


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
