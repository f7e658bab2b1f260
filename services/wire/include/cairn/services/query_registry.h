#pragma once
// Every query, declared once (rclcpp's ServiceT idea): one line of CAIRN_QUERIES names a query's
// trait, its JSON "type" (which is also its topic pair cairn/<name>/{request,reply}) and the stem
// of its C++ and IDL types. From that line follow the request/reply messages (Stem##RequestMsg,
// Stem##ReplyMsg), the JSON codec (Parse##Stem##Request, Stem##ReplyToJson), the IDL types
// (proto::Stem##Request/Reply, detail/query_idl.h) and the handler (Handle(request, context),
// services/queries). The list drives cairnd's endpoints, DdsClient::Call<Q>, `cairn query`'s
// dispatch and its list of known types, and the test that runs every docs example.
#include <string>
#include <string_view>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/services/arm_messages.h"
#include "cairn/services/fields.h"
#include "cairn/services/ginv_messages.h"
#include "cairn/services/json_codec.h"
#include "cairn/services/map_messages.h"
#include "cairn/services/path_messages.h"
#include "cairn/services/stewart_messages.h"
#include "cairn/services/tracking_messages.h"

namespace cairn::services {

// X(Trait, "name", Stem) — adding a query adds one line here (docs/design.md, "Adding a query").
#define CAIRN_QUERIES(X)                                       \
  X(PathQuery, "path", Path)                                   \
  X(StewartCheckQuery, "stewart_check", StewartCheck)          \
  X(StewartFkQuery, "stewart_fk", StewartFk)                   \
  X(StewartCalibrateQuery, "stewart_calibrate", StewartCalibrate) \
  X(StewartWorkspaceQuery, "stewart_workspace", StewartWorkspace) \
  X(ArcLengthQuery, "arc_length_estimate", ArcLength)          \
  X(PredictQuery, "predict", Predict)                          \
  X(InterceptQuery, "predict_intercept", Intercept)            \
  X(GinvQuery, "ginv", Ginv)                                   \
  X(StateTransferQuery, "state_transfer", StateTransfer)       \
  X(NullSpaceStepQuery, "null_space_step", NullSpaceStep)      \
  X(SingularityQuery, "singularity", Singularity)              \
  X(WorkspaceMapQuery, "workspace_map", WorkspaceMap)          \
  X(MapQueryQuery, "map_query", MapQuery)                      \
  X(ArmFkQuery, "arm_fk", ArmFk)                              \
  X(ArmPlanQuery, "arm_plan", ArmPlan)                        \
  X(MapSnapshotQuery, "map", Map)

#define CAIRN_DECLARE_QUERY_TRAIT(Trait, name, Stem)                                          \
  struct Trait {                                                                              \
    static constexpr const char* kName = name;                                                \
    using Request = Stem##RequestMsg;                                                         \
    using Reply = Stem##ReplyMsg;                                                             \
    template <typename R = Request>                                                           \
    static Status ParseJson(std::string_view text, R* out) {                                  \
      if constexpr (kJsonFromFields<R>) return ParseRequestFields(text, out);                 \
      else return Parse##Stem##Request(text, out);                                            \
    }                                                                                         \
    template <typename R = Reply>                                                             \
    static std::string ToJson(const R& reply) {                                               \
      if constexpr (kJsonFromFields<R>) return ReplyFieldsToJson(reply);                           \
      else return Stem##ReplyToJson(reply);                                                   \
    }                                                                                         \
  };
CAIRN_QUERIES(CAIRN_DECLARE_QUERY_TRAIT)
#undef CAIRN_DECLARE_QUERY_TRAIT

/// Calls f(Trait{}) for every query, in the order of CAIRN_QUERIES.
template <typename F>
void ForEachQuery(F&& f) {
#define CAIRN_VISIT_QUERY(Trait, name, Stem) f(Trait{});
  CAIRN_QUERIES(CAIRN_VISIT_QUERY)
#undef CAIRN_VISIT_QUERY
}

/// Calls f(Trait{}) for the query whose JSON type is `name`; false when there is none.
template <typename F>
bool VisitQuery(std::string_view name, F&& f) {
  bool found = false;
  ForEachQuery([&](auto q) {
    if (!found && name == decltype(q)::kName) {
      found = true;
      f(q);
    }
  });
  return found;
}

/// The JSON types of every query, in registry order ("path", "stewart_check", ...).
inline std::vector<std::string> QueryNames() {
  std::vector<std::string> names;
  ForEachQuery([&](auto q) { names.push_back(decltype(q)::kName); });
  return names;
}

/// A reply of query Q that carries only an outcome (every reply has id, status and message).
template <typename Q>
typename Q::Reply StatusReply(const std::string& id, QueryStatus status, const std::string& message) {
  typename Q::Reply reply;
  reply.id = id;
  reply.status = status;
  reply.message = message;
  return reply;
}

}  // namespace cairn::services
