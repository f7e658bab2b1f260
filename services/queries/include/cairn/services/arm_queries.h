#pragma once
// Arm query handlers: Doty 1B/1 and 2B/1, Wegerif et al. 1D/1, Zhuang et al. 2B/2.
#include "cairn/common/result.h"
#include "cairn/services/arm_messages.h"
#include "cairn/services/query_context.h"

namespace cairn::services {

/// "R"/"P" DH table, limits, capsules -> chain (validated) or an error: the arm family's one
/// place for presets and defaults.
Status ResolveArmChain(ArmChainMsg* chain);

/// The obstacles of an arm_plan request as an ArmWorld, validated: spheres, crater columns,
/// moving obstacles (and the context's tracks for use_tracks), and the map — cairnd's live map for
/// use_map, else the `map` file under the context's file policy. Also resolves the chain in place.
Result<planning::ArmWorld> ArmPlanWorld(ArmPlanRequestMsg* request, const QueryContext& context);

StateTransferReplyMsg HandleStateTransfer(const StateTransferRequestMsg& request);
/// Obstacles exactly as the request gives them (an `octree` path is opened as is).
NullSpaceStepReplyMsg HandleNullSpaceStep(const NullSpaceStepRequestMsg& request);
SingularityReplyMsg HandleSingularity(const SingularityRequestMsg& request);
WorkspaceMapReplyMsg HandleWorkspaceMap(const WorkspaceMapRequestMsg& request);

inline StateTransferReplyMsg Handle(const StateTransferRequestMsg& r, const QueryContext&) { return HandleStateTransfer(r); }
/// Adds the context's tracks for `use_tracks` and opens `octree` only under the context's file policy.
NullSpaceStepReplyMsg Handle(const NullSpaceStepRequestMsg& request, const QueryContext& context);
inline SingularityReplyMsg Handle(const SingularityRequestMsg& r, const QueryContext&) { return HandleSingularity(r); }
inline WorkspaceMapReplyMsg Handle(const WorkspaceMapRequestMsg& r, const QueryContext&) { return HandleWorkspaceMap(r); }

}  // namespace cairn::services
