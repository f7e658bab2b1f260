// JSON forms of the moving-object queries (docs/queries.md).
#include <cmath>
#include <nlohmann/json.hpp>

#include "cairn/services/tracking_messages.h"
#include "detail/json_custom.h"
#include "detail/json_request.h"

namespace cairn::services {

using nlohmann::json;
using detail::JsonError;
using detail::RequireNumber;

void detail::JsonCustom<perception::TrackSample>::Read(const json& j, perception::TrackSample& v,
                                                       const std::string& what) {
  if (!j.is_array() || j.size() != 4) throw JsonError{what + " must be [t, x, y, z]"};
  v = {RequireNumber(j[0], what), {RequireNumber(j[1], what), RequireNumber(j[2], what), RequireNumber(j[3], what)}};
}

json detail::JsonCustom<perception::TrackSample>::Write(const perception::TrackSample& v) {
  return {detail::NumberToJson(v.t), detail::NumberToJson(v.p_W.x()), detail::NumberToJson(v.p_W.y()),
          detail::NumberToJson(v.p_W.z())};
}

}  // namespace cairn::services
