#pragma once
// Internal: the JSON archives of declared fields (cairn/services/fields.h). Reading keeps the
// request rules of detail/json_request.h: numbers may be "NaN"/"Infinity" strings, sizes are
// bounded, errors name the field's path (`arm.base.position[2]`), and an unknown key is an error
// naming the nearest known one.
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "cairn/services/field_checks.h"  // RangeText
#include "cairn/services/fields.h"
#include "cairn/services/status.h"
#include "detail/json_request.h"

namespace cairn::services::detail {

template <typename T>
inline constexpr bool kIsEigen = std::is_base_of_v<Eigen::EigenBase<T>, T>;

/// Names of an enum's values in JSON; specialised beside the enum's field declarations.
template <typename E>
struct JsonEnumNames;

/// A type whose JSON form is not its fields (a track sample as [t, x, y, z], a DH table whose
/// entries may be names): specialised in detail/json_custom.h with `static void Read(const json&,
/// T&, const std::string& what)` and `static json Write(const T&)`, defined in the family's
/// `<family>_json.cc`. Wherever the type appears, the archives use it.
template <typename T>
struct JsonCustom {
  static constexpr bool kCustom = false;
};

inline std::string FieldPath(const std::string& where, std::string_view key) {
  return where.empty() ? std::string(key) : where + "." + std::string(key);
}

inline std::string Shown(const nlohmann::json& j) {
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).substr(0, 80);
}

// ---- reading

template <typename T>
void ReadJsonValue(const nlohmann::json& j, T& v, const std::string& what, const FieldRule& rule);

/// Collects a declared type's keys (for the unknown-key check before anything is read).
struct JsonKeyCollector {
  std::vector<std::string_view> keys;
  template <typename T, typename Get, typename Has>
  void operator()(const char* key, T& v, Get&&, Has&&, const FieldRule& rule) {
    if constexpr (kHasFields<T>) {
      if (rule.json_flat) {
        FieldsOf<std::remove_cv_t<T>>::Visit(*this, v);
        return;
      }
    }
    keys.push_back(key);
  }
};

struct JsonObjectReader {
  const nlohmann::json& j;
  std::string where;
  template <typename T, typename Get, typename Has>
  void operator()(const char* key, T& v, Get&&, Has&&, const FieldRule& rule) {
    if constexpr (kHasFields<T>) {
      if (rule.json_flat) {
        FieldsOf<T>::Visit(*this, v);
        return;
      }
    }
    if (!j.contains(key)) {
      if (rule.required) throw JsonError{where + (where.empty() ? "" : ": ") + "missing field " + key};
      return;
    }
    ReadJsonValue(j.at(key), v, FieldPath(where, key), rule);
  }
};

/// Reads object `j` into declared type T: unknown keys first, then every field.
template <typename T>
void ReadJsonObject(const nlohmann::json& j, T& v, const std::string& where,
                    std::initializer_list<std::string_view> extra_keys = {}) {
  if (!j.is_object()) throw JsonError{(where.empty() ? "request" : where) + " must be an object"};
  JsonKeyCollector keys;
  // One at a time: GCC 12 sees a null memmove in vector::assign here once the key list of a
  // one-field message (`map`'s request) is inlined (-Wnonnull, a false positive).
  for (std::string_view k : extra_keys) keys.keys.push_back(k);
  FieldsOf<T>::Visit(keys, v);
  CheckKeys(j, keys.keys, where);
  JsonObjectReader reader{j, where};
  FieldsOf<T>::Visit(reader, v);
}

template <typename T>
T ReadInteger(const nlohmann::json& j, const std::string& what, const FieldRule& rule) {
  const double lo = std::max(rule.lo, static_cast<double>(std::numeric_limits<T>::lowest()));
  const double hi = std::min(rule.hi, static_cast<double>(std::numeric_limits<T>::max()));
  double v = 0;
  const bool number = JsonNumber(j, &v);
  if (!number || !(v == std::floor(v)) || v < lo || v > hi) {
    if (rule.explain) throw JsonError{what + " must be " + rule.explain + ", got " + Shown(j)};
    if (!number) throw JsonError{what + " must be a number, got " + Shown(j)};
    throw JsonError{what + " must be an integer in " + RangeText(lo) + ".." + RangeText(hi) + ", got " + Shown(j)};
  }
  return static_cast<T>(v);
}

template <typename T>
void ReadJsonValue(const nlohmann::json& j, T& v, const std::string& what, const FieldRule& rule) {
  if constexpr (IsOptional<T>::value) {
    v.emplace();
    ReadJsonValue(j, *v, what, rule);
  } else if constexpr (JsonCustom<T>::kCustom) {
    JsonCustom<T>::Read(j, v, what);
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (!j.is_string()) throw JsonError{what + " must be " + (rule.explain ? rule.explain : "a string") + ", got " + Shown(j)};
    v = j.get<std::string>();
  } else if constexpr (std::is_same_v<T, bool>) {
    if (!j.is_boolean()) throw JsonError{what + " must be true or false, got " + Shown(j)};
    v = j.get<bool>();
  } else if constexpr (std::is_enum_v<T>) {
    if (j.is_string())
      for (const auto& [value, name] : JsonEnumNames<T>::kNames)
        if (j.get_ref<const std::string&>() == name) {
          v = value;
          return;
        }
    std::string names;
    for (const auto& [value, name] : JsonEnumNames<T>::kNames) names += std::string(names.empty() ? "" : ", ") + name;
    throw JsonError{what + " must be one of " + names + ", got " + Shown(j)};
  } else if constexpr (std::is_integral_v<T>) {
    v = ReadInteger<T>(j, what, rule);
  } else if constexpr (std::is_floating_point_v<T>) {
    double x = 0;
    if (!JsonNumber(j, &x)) throw JsonError{what + " must be " + (rule.explain ? rule.explain : "a number") + ", got " + Shown(j)};
    v = static_cast<T>(x);
    if ((std::isfinite(rule.lo) || std::isfinite(rule.hi)) && !(v >= rule.lo && v <= rule.hi))
      throw JsonError{what + " must be in [" + RangeText(rule.lo) + ", " + RangeText(rule.hi) + "], got " + Shown(j)};
  } else if constexpr (kIsEigen<T>) {
    if constexpr (T::ColsAtCompileTime == 1) {
      v = RequireVector(j, what, T::RowsAtCompileTime > 0 ? T::RowsAtCompileTime : rule.size, rule.max_size);
    } else {
      const Eigen::MatrixXd m = RequireMatrix(j, what);
      if ((T::RowsAtCompileTime > 0 && m.rows() != T::RowsAtCompileTime) ||
          (T::ColsAtCompileTime > 0 && m.cols() != T::ColsAtCompileTime))
        throw JsonError{what + " must be " + std::to_string(T::RowsAtCompileTime) + " x " +
                        std::to_string(T::ColsAtCompileTime)};
      v = m;
    }
  } else if constexpr (IsStdVector<T>::value) {
    if (!j.is_array()) throw JsonError{what + " must be an array"};
    if (rule.size > 0 && static_cast<int>(j.size()) != rule.size)
      throw JsonError{what + " must have " + std::to_string(rule.size) + " entries, got " + std::to_string(j.size())};
    if (static_cast<int>(j.size()) > rule.max_size)
      throw JsonError{what + " has more than " + std::to_string(rule.max_size) + " entries"};
    v.clear();
    v.reserve(j.size());
    FieldRule inner;  // a vector of vectors: each inner one within its own declared bound
    inner.max_size = rule.element_max_size;
    for (size_t i = 0; i < j.size(); ++i) {
      typename T::value_type e{};
      ReadJsonValue(j[i], e, what + "[" + std::to_string(i) + "]", inner);
      v.push_back(std::move(e));
    }
  } else if constexpr (IsStdArray<T>::value) {
    if (!j.is_array() || j.size() != v.size())
      throw JsonError{what + " must be an array of " + std::to_string(v.size()) + " entries"};
    for (size_t i = 0; i < v.size(); ++i) ReadJsonValue(j[i], v[i], what + "[" + std::to_string(i) + "]", FieldRule{});
  } else if constexpr (kHasFields<T>) {
    ReadJsonObject(j, v, what);
  } else {
    static_assert(kHasFields<T>, "a JSON field type needs CAIRN_FIELDS or a JsonCustom specialisation");
  }
}

// ---- writing

template <typename T>
nlohmann::json WriteJsonValue(const T& v);

struct JsonObjectWriter {
  nlohmann::json& out;
  bool failed_reply = false;  // a reply whose status is not OK: only Always() fields
  template <typename T, typename Get, typename Has>
  void operator()(const char* key, const T& v, Get&&, Has&&, const FieldRule& rule) {
    if (!rule.written || (failed_reply && !rule.always)) return;
    if constexpr (IsOptional<T>::value) {
      if (!v) return;
      (*this)(key, *v, nullptr, nullptr, rule);
    } else {
      if constexpr (kHasFields<T>) {
        if (rule.json_flat) {
          FieldsOf<T>::Visit(*this, v);
          return;
        }
      }
      if constexpr (IsStdVector<T>::value || std::is_same_v<T, std::string>) {
        if (rule.omit_empty && v.empty()) return;
      }
      out[key] = WriteJsonValue(v);
    }
  }
};

template <typename T>
nlohmann::json WriteJsonValue(const T& v) {
  if constexpr (JsonCustom<T>::kCustom) {
    return JsonCustom<T>::Write(v);
  } else if constexpr (std::is_same_v<T, QueryStatus>) {
    return std::string(ToString(v));
  } else if constexpr (std::is_same_v<T, std::string> || std::is_same_v<T, bool>) {
    return v;
  } else if constexpr (std::is_enum_v<T>) {
    for (const auto& [value, name] : JsonEnumNames<T>::kNames)
      if (value == v) return name;
    return static_cast<int>(v);
  } else if constexpr (std::is_integral_v<T>) {
    return v;
  } else if constexpr (std::is_floating_point_v<T>) {
    return NumberToJson(v);
  } else if constexpr (kIsEigen<T>) {
    if constexpr (T::ColsAtCompileTime == 1) {
      nlohmann::json a = nlohmann::json::array();
      for (int i = 0; i < v.size(); ++i) a.push_back(NumberToJson(v[i]));
      return a;
    } else {
      nlohmann::json rows = nlohmann::json::array();
      for (int r = 0; r < v.rows(); ++r) {
        nlohmann::json row = nlohmann::json::array();
        for (int c = 0; c < v.cols(); ++c) row.push_back(NumberToJson(v(r, c)));
        rows.push_back(row);
      }
      return rows;
    }
  } else if constexpr (IsStdVector<T>::value || IsStdArray<T>::value) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& e : v) a.push_back(WriteJsonValue(e));
    return a;
  } else if constexpr (kHasFields<T>) {
    nlohmann::json o = nlohmann::json::object();
    JsonObjectWriter writer{o};
    FieldsOf<T>::Visit(writer, v);
    return o;
  } else {
    static_assert(kHasFields<T>, "a JSON field type needs CAIRN_FIELDS or a JsonCustom specialisation");
    return nullptr;
  }
}

}  // namespace cairn::services::detail
