#pragma once
// Every query's Validate and Handle, declared from its CAIRN_QUERIES line:
//   Status Validate(const Stem##RequestMsg& request, const QueryContext& context);
//   Stem##ReplyMsg Handle(const Stem##RequestMsg& request, const QueryContext& context);
// A new query defines both in its family's `<family>_queries.cc` and needs no declaration of its
// own. cairnd, `cairn query` and the tests call handlers through this header.
#include <atomic>
#include <cstdint>
#include <type_traits>
#include <utility>

#include "cairn/services/arm_queries.h"
#include "cairn/services/field_checks.h"
#include "cairn/services/ginv_queries.h"
#include "cairn/services/map_queries.h"
#include "cairn/services/path_queries.h"
#include "cairn/services/query_context.h"
#include "cairn/services/query_registry.h"
#include "cairn/services/stewart_queries.h"
#include "cairn/services/tracking_queries.h"

namespace cairn::services {

// Every query's cross-field rules and handler, declared from its CAIRN_QUERIES line; each family
// defines both in its `<family>_queries.cc` (a Validate with no rules beyond the fields' own
// returns Status()).
#define CAIRN_DECLARE_HANDLER(Trait, name, Stem)                                      \
  Status Validate(const Stem##RequestMsg& request, const QueryContext& context);      \
  Stem##ReplyMsg Handle(const Stem##RequestMsg& request, const QueryContext& context);
CAIRN_QUERIES(CAIRN_DECLARE_HANDLER)
#undef CAIRN_DECLARE_HANDLER

/// What a request without a normalisation gets (the default below): nothing to resolve.
struct NoNormalization {};
/// A request's normalisation, before its validation: names resolved into what they name (an arm
/// preset into its DH table, `use_tracks` into the context's tracks, a map name into the file the
/// context's policy allows). A message with one has its own overload, returning Status, beside
/// its handler (arm_queries.h); Answer then validates and handles the normalised copy.
template <typename Request>
NoNormalization Normalize(Request*, const QueryContext&) {
  return {};
}

namespace detail {
template <typename Request>
inline constexpr bool kNormalizes =
    !std::is_same_v<decltype(Normalize(std::declval<Request*>(), std::declval<const QueryContext&>())), NoNormalization>;

/// How many requests ValidateRequest has checked in this process (the test that every request is
/// validated exactly once on its way to its handler reads it).
inline std::atomic<uint64_t> request_validations{0};
}  // namespace detail

/// The one validation of a (normalised) request on its way to its handler: the declared rules of its fields
/// (sequence sizes, number ranges: what the JSON reader checks as it reads, applied to the
/// message, so a request that came over DDS meets them too), then its cross-field rules
/// (Validate). Answer runs it; handlers trust what passed.
template <typename Q>
Status ValidateRequest(const typename Q::Request& request, const QueryContext& context) {
  detail::request_validations.fetch_add(1, std::memory_order_relaxed);
  CAIRN_RETURN_IF_ERROR(detail::CheckRequestRules(request));
  return Validate(request, context);
}

/// A request answered as cairnd and `cairn query` answer it: validated once, then handled; an
/// invalid request is answered INVALID_REQUEST with the reason, echoing its id.
template <typename Q>
typename Q::Reply Answer(const typename Q::Request& request, const QueryContext& context) {
  using Request = typename Q::Request;
  const auto validated_answer = [&](const Request& r) {
    if (Status invalid = ValidateRequest<Q>(r, context); !invalid.ok())
      return StatusReply<Q>(r.id, QueryStatus::kInvalidRequest, invalid.message());
    return Handle(r, context);
  };
  if constexpr (detail::kNormalizes<Request>) {
    Request normalized = request;
    if (Status unresolved = Normalize(&normalized, context); !unresolved.ok())
      return StatusReply<Q>(request.id, QueryStatus::kInvalidRequest, unresolved.message());
    return validated_answer(normalized);
  } else {
    return validated_answer(request);
  }
}

}  // namespace cairn::services
