// Every registered query's JSON decoder + handler + reply encoder, as `cairn query` runs them
// (Hostile input, item 5). A finding is a crash, a sanitizer report, an exception escaping, a
// reply that is not valid JSON, or a reply that does not echo the request's id.
#include <nlohmann/json.hpp>

#include "cairn/services/handlers.h"
#include "cairn/services/json_codec.h"
#include "cairn/services/query_registry.h"
#include "fuzz/fuzz_support.h"

using namespace cairn::services;  // NOLINT

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto type = RequestType(text);
  if (!type) return 0;
  VisitQuery(*type, [&](auto q) {
    using Q = decltype(q);
    typename Q::Request request;
    std::string out;
    if (auto st = Q::ParseJson(text, &request); !st.ok()) {
      out = Q::ToJson(StatusReply<Q>(request.id, QueryStatus::kInvalidRequest, st.message()));
    } else {
      if (cairn::fuzz::TooSlowUnderSanitizers(request)) return;
      // As cairnd answers: validated once, then handled.
    const auto reply = Answer<Q>(request, cairn::fuzz::ServedContext());
      if (reply.id != request.id) cairn::fuzz::Fail();
      out = Q::ToJson(reply);
    }
    if (!nlohmann::json::accept(out)) cairn::fuzz::Fail();
  });
  return 0;
}
