#pragma once
// Internal: the types whose JSON form is hand-written (see JsonCustom in fields_json.h). Each is
// defined in its family's `<family>_json.cc`.
#include "cairn/perception/arc_length_filter.h"
#include "cairn/services/arm_messages.h"
#include "cairn/services/map_messages.h"
#include "cairn/services/path_messages.h"
#include "cairn/services/stewart_messages.h"
#include "detail/fields_json.h"

namespace cairn::services::detail {

// A JsonCustom specialisation: Read and Write defined in the family's `<family>_json.cc`.
#define CAIRN_JSON_CUSTOM(...)                                                               \
  template <>                                                                                \
  struct JsonCustom<__VA_ARGS__> {                                                           \
    static constexpr bool kCustom = true;                                                    \
    static void Read(const nlohmann::json& j, __VA_ARGS__& v, const std::string& what);      \
    static nlohmann::json Write(const __VA_ARGS__& v);                                       \
  }

/// A track sample as `[t, x, y, z]` (moving-object queries).
CAIRN_JSON_CUSTOM(perception::TrackSample);

/// A point `[x, y]`.
CAIRN_JSON_CUSTOM(geometry::Vec2);

/// Craters: `[[[x, y], ...], ...]`; errors name "crater i vertex k".
CAIRN_JSON_CUSTOM(std::vector<geometry::Ring>);

/// `[{"id", "position": [x, y, z], "velocity", "curvature", "radius"}, ...]` (at most 1000).
CAIRN_JSON_CUSTOM(std::vector<MovingObstacleMsg>);

/// An arm chain: a preset name or {"dh": [...], "limits", "capsules"} (names allowed in DH entries).
CAIRN_JSON_CUSTOM(ArmChainMsg);

/// A platform preset name ("space_emulator") or a layout {"base", "plate", "leg_min", ...}.
CAIRN_JSON_CUSTOM(StewartPlatformMsg);

/// {"poses": [...]} or {"from", "to", "duration", "accel_time" (default duration / 4)}, "period".
CAIRN_JSON_CUSTOM(geometry::PlatformTrajectory);

/// Bytes as one base64 string (RFC 4648, padded): the `map` reply's OctoMap stream.
CAIRN_JSON_CUSTOM(ByteString);

}  // namespace cairn::services::detail
