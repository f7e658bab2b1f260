#pragma once
// Internal: shared parsing of JSON request documents (number forms, error reporting, id recovery).
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace cairn::services::detail {

/// A request field that cannot be used; its message becomes the INVALID_REQUEST message.
struct JsonError {
  std::string message;
};

/// A number, or one of the strings "NaN", "Infinity", "-Infinity" (JSON has no non-finite numbers).
inline bool JsonNumber(const nlohmann::json& j, double* out) {
  if (j.is_number()) {
    *out = j.get<double>();
    return true;
  }
  if (j.is_string()) {
    const auto& s = j.get_ref<const std::string&>();
    if (s == "NaN" || s == "nan") *out = std::numeric_limits<double>::quiet_NaN();
    else if (s == "Infinity" || s == "inf") *out = std::numeric_limits<double>::infinity();
    else if (s == "-Infinity" || s == "-inf") *out = -std::numeric_limits<double>::infinity();
    else return false;
    return true;
  }
  return false;
}

/// JsonNumber or throw JsonError naming `what`.
inline double RequireNumber(const nlohmann::json& j, const std::string& what) {
  double v;
  if (!JsonNumber(j, &v)) throw JsonError{what + " must be a number, got " + j.dump().substr(0, 80)};
  return v;
}

inline const nlohmann::json& RequireField(const nlohmann::json& j, const char* name,
                                          const std::string& where = "") {
  if (!j.is_object() || !j.contains(name))
    throw JsonError{where + (where.empty() ? "" : ": ") + "missing field " + name};
  return j.at(name);
}

/// Parses `text` as a JSON object, copies a string "id" into `*id` (so an error reply can echo
/// it), and runs `fill(json)`; a JsonError or json exception becomes `*error`.
template <typename Fill>
bool ParseRequestObject(std::string_view text, std::string* id, std::string* error, Fill&& fill) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::parse_error& e) {
    *error = std::string("malformed JSON: ") + e.what();
    return false;
  }
  if (!j.is_object()) {
    *error = "request must be a JSON object";
    return false;
  }
  if (j.contains("id") && j["id"].is_string()) *id = j["id"].get<std::string>();
  try {
    fill(j);
  } catch (const JsonError& e) {
    *error = e.message;
    return false;
  } catch (const nlohmann::json::exception& e) {
    *error = e.what();
    return false;
  }
  return true;
}

}  // namespace cairn::services::detail
