#pragma once
// Internal to services/: the IDL types of every registered query (fastddsgen's proto::Stem##Request
// and Stem##Reply with their PubSubTypes), derived from the same CAIRN_QUERIES line.
#include "cairn/proto/cairnPubSubTypes.h"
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

}  // namespace cairn::services::detail
