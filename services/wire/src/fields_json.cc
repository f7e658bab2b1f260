// The JSON forms of every declared query message, from its field declaration (fields.h).
#include "detail/fields_json.h"
#include "detail/json_custom.h"

#include "cairn/services/json_codec.h"
#include "cairn/services/query_registry.h"

namespace cairn::services {

template <typename Msg>
Status ParseRequestFields(std::string_view text, Msg* out) {
  if constexpr (kJsonFromFields<Msg>) {
    *out = {};
    return detail::ParseRequestObject(text, &out->id, [&](const nlohmann::json& j) {
      detail::ReadJsonObject(j, *out, "", {"type"});
    });
  } else {
    (void)text, (void)out;
    return Error{"no field declaration"};
  }
}

template <typename Msg>
std::string RequestFieldsToJson(const Msg& request, std::string_view type, int indent) {
  nlohmann::json j = nlohmann::json::object();
  if constexpr (kJsonFromFields<Msg>) {
    detail::JsonObjectWriter writer{j};
    FieldsOf<Msg>::Visit(writer, request);
  }
  j["type"] = std::string(type);
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

template <typename Msg>
std::string ReplyFieldsToJson(const Msg& reply, int indent) {
  nlohmann::json j = {{"id", reply.id}, {"status", std::string(ToString(reply.status))}, {"message", reply.message}};
  if constexpr (kJsonFromFields<Msg>) {
    detail::JsonObjectWriter writer{j, reply.status != QueryStatus::kOk};
    FieldsOf<Msg>::Visit(writer, reply);
  }
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

#define CAIRN_INSTANTIATE_FIELDS_JSON(Trait, name, Stem)                                                \
  template Status ParseRequestFields<Stem##RequestMsg>(std::string_view, Stem##RequestMsg*);       \
  template std::string RequestFieldsToJson<Stem##RequestMsg>(const Stem##RequestMsg&, std::string_view, int); \
  template std::string ReplyFieldsToJson<Stem##ReplyMsg>(const Stem##ReplyMsg&, int);
CAIRN_QUERIES(CAIRN_INSTANTIATE_FIELDS_JSON)
#undef CAIRN_INSTANTIATE_FIELDS_JSON

}  // namespace cairn::services
