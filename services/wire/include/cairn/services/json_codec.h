#pragma once
// JSON forms of the queries (docs/queries.md). Numbers may also be given as the strings "NaN",
// "Infinity" and "-Infinity" so that non-finite inputs can be expressed (and rejected).
#include <optional>
#include <string>
#include <nlohmann/json_fwd.hpp>
#include <string_view>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/services/path_messages.h"

namespace cairn::services {

/// Any JSON document a user or a client hands Cairn (requests, spec and table files), parsed
/// within the request limits (size, nesting depth, UTF-8, number range); nothing is thrown.
Status ParseJsonDocument(std::string_view text, nlohmann::json* out);

/// The "type" field of a request document ("path", ...), or an error.
Result<std::string> RequestType(std::string_view json_text);


/// `[{"id": "...", "position": [x, y, z], "velocity": [...], "curvature": k, "radius": r}, ...]`
Status ParseMovingObstacles(const nlohmann::json& j, std::vector<MovingObstacleMsg>* out);
Status ParsePathReply(std::string_view json_text, PathReplyMsg* out);

/// Crater files: {"craters": [[[x,y],...],...]} (extra fields ignored).
Status ParseCraters(std::string_view json_text, std::vector<geometry::Ring>* out);
std::string CratersToJson(const std::vector<geometry::Ring>& craters);

/// A request, crater or spec file: regular files only, at most the request size limit; the
/// error names the path and the OS's reason.
Result<std::string> ReadFile(const std::string& path);
/// ReadFile + ParseCraters; the error names the file.
Result<std::vector<geometry::Ring>> ReadCraterFile(const std::string& path);

}  // namespace cairn::services
