#pragma once
// Internal: shared parsing of JSON request documents (number forms, error reporting, id recovery).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/services/json_keys.h"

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
  if (!JsonNumber(j, &v)) throw JsonError{what + " must be a number, got " + j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).substr(0, 80)};
  return v;
}

/// An integer in [lo, hi] (given as a JSON number without fraction); throws JsonError naming `what`
/// otherwise, so no out-of-range double is ever converted to int.
inline int RequireInt(const nlohmann::json& j, const std::string& what, int lo, int hi) {
  const double v = RequireNumber(j, what);
  if (!(v == std::floor(v)) || v < lo || v > hi)
    throw JsonError{what + " must be an integer in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " +
                    j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).substr(0, 80)};
  return static_cast<int>(v);
}

/// Rejects a key of object `j` that is not in `known` (a misspelled optional field would otherwise
/// be ignored silently), naming the nearest known key: `"chord_tolerence"` -> "unknown field
/// chord_tolerence; did you mean chord_tolerance?". `where` prefixes nested objects ("chain").
template <typename Keys>
void CheckKeys(const nlohmann::json& j, const Keys& known, const std::string& where = "") {
  std::string message = UnknownKeyMessage(j, known, where);
  if (!message.empty()) throw JsonError{std::move(message)};
}

inline void CheckKeys(const nlohmann::json& j, std::initializer_list<std::string_view> known,
                      const std::string& where = "") {
  CheckKeys<std::initializer_list<std::string_view>>(j, known, where);
}

inline const nlohmann::json& RequireField(const nlohmann::json& j, const char* name,
                                          const std::string& where = "") {
  if (!j.is_object() || !j.contains(name))
    throw JsonError{where + (where.empty() ? "" : ": ") + "missing field " + name};
  return j.at(name);
}

/// A rows x cols matrix from an array of equal-length rows of numbers (at most 1000 x 1000).
inline Eigen::MatrixXd RequireMatrix(const nlohmann::json& j, const std::string& what) {
  if (!j.is_array() || j.empty() || !j[0].is_array() || j[0].empty())
    throw JsonError{what + " must be a non-empty array of rows"};
  const size_t rows = j.size(), cols = j[0].size();
  if (rows > 1000 || cols > 1000) throw JsonError{what + " is larger than 1000 x 1000"};
  Eigen::MatrixXd M(rows, cols);
  for (size_t r = 0; r < rows; ++r) {
    if (!j[r].is_array() || j[r].size() != cols)
      throw JsonError{what + " row " + std::to_string(r) + " must have " + std::to_string(cols) + " entries"};
    for (size_t c = 0; c < cols; ++c)
      M(r, c) = RequireNumber(j[r][c], what + "[" + std::to_string(r) + "][" + std::to_string(c) + "]");
  }
  return M;
}

/// A vector of numbers (at most `max_size`; `size` > 0 demands exactly that many).
inline Eigen::VectorXd RequireVector(const nlohmann::json& j, const std::string& what, int size = 0,
                                     int max_size = 100000) {
  if (!j.is_array()) throw JsonError{what + " must be an array of numbers"};
  if (size > 0 && static_cast<int>(j.size()) != size)
    throw JsonError{what + " must have " + std::to_string(size) + " entries, got " + std::to_string(j.size())};
  if (static_cast<int>(j.size()) > max_size)
    throw JsonError{what + " has more than " + std::to_string(max_size) + " entries"};
  Eigen::VectorXd v(j.size());
  for (size_t i = 0; i < j.size(); ++i) v[i] = RequireNumber(j[i], what + "[" + std::to_string(i) + "]");
  return v;
}

inline nlohmann::json ToJson(const Eigen::MatrixXd& M) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < M.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int k = 0; k < M.cols(); ++k) row.push_back(M(i, k));
    rows.push_back(row);
  }
  return rows;
}

inline nlohmann::json ToJson(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

/// A number for JSON: finite values as numbers, others as "NaN" / "Infinity" / "-Infinity".
inline nlohmann::json NumberToJson(double v) {
  if (std::isfinite(v)) return v;
  if (std::isnan(v)) return "NaN";
  return v > 0 ? "Infinity" : "-Infinity";
}

/// Limits of a request document (docs/queries.md, "Limits"): checked before the parser runs, so
/// neither deep nesting (recursion) nor size can exhaust the process.
inline constexpr size_t kMaxJsonBytes = 64u << 20;
inline constexpr int kMaxJsonDepth = 64;

/// Parses a whole JSON document within the limits above. Every failure — malformed text, invalid
/// UTF-8, a number outside double's range (1e999), nesting deeper than kMaxJsonDepth — becomes
/// `*error`; nothing is thrown.
inline Status ParseJsonDocument(std::string_view text, nlohmann::json* out) {
  if (text.size() > kMaxJsonBytes) {
    return Error{"request document has " + std::to_string(text.size()) + " bytes, more than the limit of " +
             std::to_string(kMaxJsonBytes)};
  }
  int depth = 0;
  bool in_string = false, escaped = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth) {
        return Error{"request document nests deeper than " + std::to_string(kMaxJsonDepth) + " levels (byte " +
                 std::to_string(i) + ")"};
      }
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  try {
    *out = nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::out_of_range& e) {
    return Error{std::string("number out of range: ") + e.what()};
  } catch (const nlohmann::json::exception& e) {
    return Error{std::string("malformed JSON: ") + e.what()};
  }
  return Status();
}

/// Parses `text` as a JSON object, copies a string "id" into `*id` (so an error reply can echo
/// it), and runs `fill(json)`; a JsonError or json exception becomes `*error`.
template <typename Fill>
Status ParseRequestObject(std::string_view text, std::string* id, Fill&& fill) {
  nlohmann::json j;
  CAIRN_RETURN_IF_ERROR(ParseJsonDocument(text, &j));
  if (!j.is_object()) {
    return Error{"request must be a JSON object"};
  }
  if (j.contains("id") && j["id"].is_string()) *id = j["id"].get<std::string>();
  try {
    fill(j);
  } catch (const JsonError& e) {
    return Error{e.message};
  } catch (const nlohmann::json::exception& e) {
    return Error{e.what()};
  } catch (const std::exception& e) {
    return Error{std::string("request could not be read: ") + e.what()};
  }
  return Status();
}

}  // namespace cairn::services::detail
