// The CDR decoding of every request type as cairnd receives it off the wire, then the same
// IDL -> message conversion and handler cairnd runs (Hostile input, item 5). The first byte picks
// the query (registry order); the rest is the serialized payload.
#include <fastdds/rtps/common/SerializedPayload.h>

#include "cairn/services/handlers.h"
#include "cairn/services/detail/query_idl.h"
#include "fuzz/fuzz_support.h"

using namespace cairn::services;  // NOLINT

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 2) return 0;  // a query byte and at least one payload byte
  const size_t pick = data[0] % QueryNames().size();
  size_t k = 0;
  ForEachQuery([&](auto q) {
    if (k++ != pick) return;
    using Q = decltype(q);
    using Idl = detail::QueryIdl<Q>;
    typename Idl::RequestPubSub type;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(size - 1));
    std::memcpy(payload.data, data + 1, size - 1);
    payload.length = static_cast<uint32_t>(size - 1);
    typename Idl::Request idl;
    bool decoded = false;
    try {
      decoded = type.deserialize(&payload, &idl);
    } catch (const std::exception&) {
      decoded = false;  // Fast CDR reports a short buffer by throwing; the listener drops it
    }
    if (!decoded) return;
    const auto request = detail::FromIdl(idl);
    if (cairn::fuzz::TooSlowUnderSanitizers(request)) return;
    // As cairnd answers: validated once, then handled.
    const auto reply = Answer<Q>(request, cairn::fuzz::ServedContext());
    if (reply.id != request.id) cairn::fuzz::Fail();
    (void)detail::ToIdl(reply);
  });
  return 0;
}
