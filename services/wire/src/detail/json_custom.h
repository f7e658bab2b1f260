#pragma once
// Internal: the types whose JSON form is hand-written (see JsonCustom in fields_json.h). Each is
// defined in its family's `<family>_json.cc`.
#include "cairn/perception/arc_length_filter.h"
#include "detail/fields_json.h"

namespace cairn::services::detail {

/// A track sample as `[t, x, y, z]` (moving-object queries).
template <>
struct JsonCustom<perception::TrackSample> {
  static constexpr bool kCustom = true;
  static void Read(const nlohmann::json& j, perception::TrackSample& v, const std::string& what);
  static nlohmann::json Write(const perception::TrackSample& v);
};

}  // namespace cairn::services::detail
