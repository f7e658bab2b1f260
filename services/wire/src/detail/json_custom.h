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

/// A track sample as `[t, x, y, z]` (moving-object queries).
template <>
struct JsonCustom<perception::TrackSample> {
  static constexpr bool kCustom = true;
  static void Read(const nlohmann::json& j, perception::TrackSample& v, const std::string& what);
  static nlohmann::json Write(const perception::TrackSample& v);
};

/// A point `[x, y]`.
template <>
struct JsonCustom<geometry::Vec2> {
  static constexpr bool kCustom = true;
  static void Read(const nlohmann::json& j, geometry::Vec2& v, const std::string& what);
  static nlohmann::json Write(const geometry::Vec2& v);
};

/// Craters: `[[[x, y], ...], ...]`; errors name "crater i vertex k".
template <>
struct JsonCustom<std::vector<geometry::Ring>> {
  static constexpr bool kCustom = true;
  static void Read(const nlohmann::json& j, std::vector<geometry::Ring>& v, const std::string& what);
  static nlohmann::json Write(const std::vector<geometry::Ring>& v);
};

/// `[{"id", "position": [x, y, z], "velocity", "curvature", "radius"}, ...]` (at most 1000).
template <>
struct JsonCustom<std::vector<MovingObstacleMsg>> {
  static constexpr bool kCustom = true;
  static void Read(const nlohmann::json& j, std::vector<MovingObstacleMsg>& v, const std::string& what);
  static nlohmann::json Write(const std::vector<MovingObstacleMsg>& v);
};

/// An arm chain: a preset name or {"dh": [...], "limits", "capsules"} (names allowed in DH entries).
template <>
struct JsonCustom<ArmChainMsg> {
  static constexpr bool kCustom = true;
  static void Read(const nlohmann::json& j, ArmChainMsg& v, const std::string& what);
  static nlohmann::json Write(const ArmChainMsg& v);
};

/// A platform preset name ("space_emulator") or a layout {"base", "plate", "leg_min", ...}.
template <>
struct JsonCustom<StewartPlatformMsg> {
  static constexpr bool kCustom = true;
  static void Read(const nlohmann::json& j, StewartPlatformMsg& v, const std::string& what);
  static nlohmann::json Write(const StewartPlatformMsg& v);
};

/// {"poses": [...]} or {"from", "to", "duration", "accel_time" (default duration / 4)}, "period".
template <>
struct JsonCustom<geometry::PlatformTrajectory> {
  static constexpr bool kCustom = true;
  static void Read(const nlohmann::json& j, geometry::PlatformTrajectory& v, const std::string& what);
  static nlohmann::json Write(const geometry::PlatformTrajectory& v);
};

/// Bytes as one base64 string (RFC 4648, padded): the `map` reply's OctoMap stream.
template <>
struct JsonCustom<ByteString> {
  static constexpr bool kCustom = true;
  static void Read(const nlohmann::json& j, ByteString& v, const std::string& what);
  static nlohmann::json Write(const ByteString& v);
};

}  // namespace cairn::services::detail
