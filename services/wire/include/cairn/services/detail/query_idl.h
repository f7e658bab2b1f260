#pragma once
// Internal to services/: the IDL types of every registered query (fastddsgen's proto::Stem##Request
// and Stem##Reply with their PubSubTypes), derived from the same CAIRN_QUERIES line.
#include "cairn/proto/cairnPubSubTypes.h"
#include "cairn/services/detail/fields_idl.h"
#include "cairn/services/detail/idl_conversions.h"
#include "cairn/services/query_registry.h"

namespace cairn::services::detail {

template <typename Q>
struct QueryIdl;

#define CAIRN_DECLARE_QUERY_IDL(Trait, name, Stem)                \
  template <>                                                     \
  struct QueryIdl<Trait> {                                        \
    using Request = proto::Stem##Request;                         \
    using Reply = proto::Stem##Reply;                             \
    using RequestPubSub = proto::Stem##RequestPubSubType;         \
    using ReplyPubSub = proto::Stem##ReplyPubSubType;             \
  };
CAIRN_QUERIES(CAIRN_DECLARE_QUERY_IDL)
#undef CAIRN_DECLARE_QUERY_IDL

/// The IDL type of a query message and the message of an IDL type (from the same lines).
template <typename T>
struct IdlOfMessage;
template <typename T>
struct MessageOfIdl;
#define CAIRN_DECLARE_IDL_PAIRS(Trait, name, Stem)                                   \
  template <>                                                                        \
  struct IdlOfMessage<Stem##RequestMsg> {                                            \
    using type = proto::Stem##Request;                                               \
  };                                                                                 \
  template <>                                                                        \
  struct IdlOfMessage<Stem##ReplyMsg> {                                              \
    using type = proto::Stem##Reply;                                                 \
  };                                                                                 \
  template <>                                                                        \
  struct MessageOfIdl<proto::Stem##Request> {                                        \
    using type = Stem##RequestMsg;                                                   \
  };                                                                                 \
  template <>                                                                        \
  struct MessageOfIdl<proto::Stem##Reply> {                                          \
    using type = Stem##ReplyMsg;                                                     \
  };
CAIRN_QUERIES(CAIRN_DECLARE_IDL_PAIRS)
#undef CAIRN_DECLARE_IDL_PAIRS

/// ToIdl / FromIdl of every query message whose fields are declared (the others keep their
/// hand-written overloads in idl_conversions.h).
template <typename Msg, std::enable_if_t<kHasFields<Msg>, int> = 0>
typename IdlOfMessage<Msg>::type ToIdl(const Msg& m) {
  return FieldsToIdl<typename IdlOfMessage<Msg>::type>(m);
}
template <typename Idl, typename Msg = typename MessageOfIdl<Idl>::type, std::enable_if_t<kHasFields<Msg>, int> = 0>
Msg FromIdl(const Idl& in) {
  return FieldsFromIdl<Msg>(in);
}

}  // namespace cairn::services::detail
