#pragma once
// Internal: shared parsing of JSON request documents (number forms, error reporting, id recovery).
#include <Eigen/Core>
#include <cmath>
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
