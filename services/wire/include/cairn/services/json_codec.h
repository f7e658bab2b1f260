#pragma once
// JSON forms of the queries (docs/queries.md). Numbers may also be given as the strings "NaN",
// "Infinity" and "-Infinity" so that non-finite inputs can be expressed (and rejected).
#include <optional>
#include <string>
#include <nlohmann/json_fwd.hpp>
#include <string_view>
#include <vector>

#include "cairn/services/path_messages.h"

namespace cairn::services {

/// The "type" field of a request document ("path", ...), or an error.
std::optional<std::string> RequestType(std::string_view json_text, std::string* error);


/// `[{"id": "...", "position": [x, y, z], "velocity": [...], "curvature": k, "radius": r}, ...]`
bool ParseMovingObstacles(const nlohmann::json& j, std::vector<MovingObstacleMsg>* out, std::string* error);
bool ParsePathReply(std::string_view json_text, PathReplyMsg* out, std::string* error);

/// Crater files: {"craters": [[[x,y],...],...]} (extra fields ignored).
bool ParseCraters(std::string_view json_text, std::vector<geometry::Ring>* out, std::string* error);
std::string CratersToJson(const std::vector<geometry::Ring>& craters);

std::optional<std::string> ReadFile(const std::string& path, std::string* error);

}  // namespace cairn::services
