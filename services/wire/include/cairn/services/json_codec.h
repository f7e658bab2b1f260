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

/// JSON forms of the query messages whose fields are declared (cairn/services/fields.h): the
/// request reader (unknown keys are errors; `out->id` is kept for the error reply) and the reply
/// writer (id, status, message; the other fields only when the status is OK). Instantiated for
/// every query of CAIRN_QUERIES (fields_json.cc).
template <typename Msg>
bool ParseRequestFields(std::string_view json_text, Msg* out, std::string* error);
template <typename Msg>
std::string ReplyFieldsToJson(const Msg& reply, int indent = 2);

/// The "type" field of a request document ("path", ...), or an error.
std::optional<std::string> RequestType(std::string_view json_text, std::string* error);

/// Parses a path request. On failure returns false and sets `error`; `out->id` is filled
/// whenever the document has a string id, so the error reply can still echo it.
bool ParsePathRequest(std::string_view json_text, PathRequestMsg* out, std::string* error);

/// `[{"id": "...", "position": [x, y, z], "velocity": [...], "curvature": k, "radius": r}, ...]`
bool ParseMovingObstacles(const nlohmann::json& j, std::vector<MovingObstacleMsg>* out, std::string* error);
std::string PathRequestToJson(const PathRequestMsg& request);
std::string PathReplyToJson(const PathReplyMsg& reply, int indent = 2);
bool ParsePathReply(std::string_view json_text, PathReplyMsg* out, std::string* error);

/// Crater files: {"craters": [[[x,y],...],...]} (extra fields ignored).
bool ParseCraters(std::string_view json_text, std::vector<geometry::Ring>* out, std::string* error);
std::string CratersToJson(const std::vector<geometry::Ring>& craters);

std::optional<std::string> ReadFile(const std::string& path, std::string* error);

}  // namespace cairn::services
