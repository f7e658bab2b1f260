#pragma once
// Arm query handlers: Doty 1B/1 and 2B/1, Wegerif et al. 1D/1, Zhuang et al. 2B/2. Each request
// is normalised (Normalize: a chain preset resolved into its DH table, the context's tracks and
// map file taken in), validated once (the fields' declared rules, then Validate), then handled;
// Answer<Q> (handlers.h) runs the three, and the handlers trust what passed.
#include "cairn/common/result.h"
#include "cairn/services/arm_messages.h"
#include "cairn/services/query_context.h"

namespace cairn::services {

/// A named preset into its DH table (and the table as text): the arm family's one place for
/// presets. An unknown preset is an error naming the known ones.
Status ResolveArmPreset(ArmChainMsg* chain);
/// ResolveArmPreset, then the chain's validation ("chain: ..." on an error).
Status ResolveArmChain(ArmChainMsg* chain);

/// The obstacles of an arm_plan request as an ArmWorld, validated: spheres, crater columns,
/// moving obstacles (and the context's tracks for use_tracks), and the map — cairnd's live map for
/// use_map, else the `map` file under the context's file policy. Also resolves the chain in place.
/// For callers outside Answer (bench-planners); the handler builds its world from a validated request.
Result<planning::ArmWorld> ArmPlanWorld(ArmPlanRequestMsg* request, const QueryContext& context);

Status Normalize(NullSpaceStepRequestMsg* request, const QueryContext& context);
Status Normalize(SingularityRequestMsg* request, const QueryContext& context);
Status Normalize(WorkspaceMapRequestMsg* request, const QueryContext& context);
Status Normalize(ArmFkRequestMsg* request, const QueryContext& context);
Status Normalize(ArmPlanRequestMsg* request, const QueryContext& context);


/// One-shot answers without a server's context (Answer<Q> with an embedded QueryContext: files
/// named by the request are opened as given).
StateTransferReplyMsg HandleStateTransfer(const StateTransferRequestMsg& request);
NullSpaceStepReplyMsg HandleNullSpaceStep(const NullSpaceStepRequestMsg& request);
SingularityReplyMsg HandleSingularity(const SingularityRequestMsg& request);
WorkspaceMapReplyMsg HandleWorkspaceMap(const WorkspaceMapRequestMsg& request);

}  // namespace cairn::services
