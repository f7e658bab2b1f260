#pragma once
// The declared rules of a message's fields (cairn/services/fields.h: MaxSize, ElementMaxSize,
// Range) checked on the message itself, wherever it came from: cairnd checks a request that came
// over DDS against the same rules the JSON reader applies while it reads, and both sides check
// sequences before they are written. Light (no JSON, no IDL): handlers include it.
#include <Eigen/Core>
#include <cmath>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/services/fields.h"

namespace cairn::services::detail {

/// A rule's bound or a value in an error message, in full precision, "inf" spelt out (the JSON
/// reader's messages use it too).
inline std::string RangeText(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

/// Every sequence of a declared message (nested declared structs and their sequences
/// included) against its declared maximum (FieldRule::max_size). Both sides of the wire run it:
/// the sender before writing (cairnd turns a reply that fails into an error reply, the client
/// refuses to send such a request) and the receiver after reading (a length is never trusted).
struct SequenceSizeCheck {
  std::string error;  // the first violation, empty when none
  std::string prefix;
  bool ranges = false;  // also every number against its declared Range (CheckRequestRules)
  template <typename T, typename Get, typename Has>
  void operator()(const char* key, const T& v, Get&&, Has&&, const FieldRule& rule) {
    if (error.empty()) Check(prefix + key, v, rule);
  }
  template <typename T>
  void Check(const std::string& name, const T& v, const FieldRule& rule) {
    if constexpr (IsOptional<T>::value) {
      if (v) Check(name, *v, rule);
    } else if constexpr (IsStdVector<T>::value) {
      if (!Fits(name, v.size(), rule)) return;
      using E = typename T::value_type;
      FieldRule inner;
      inner.max_size = rule.element_max_size;
      if constexpr (kHasFields<E> || IsStdVector<E>::value)
        for (size_t i = 0; i < v.size() && error.empty(); ++i) Check(name + "[" + std::to_string(i) + "]", v[i], inner);
    } else if constexpr (std::is_base_of_v<Eigen::EigenBase<T>, T>) {
      if constexpr (T::SizeAtCompileTime == Eigen::Dynamic) Fits(name, static_cast<size_t>(v.size()), rule);
    } else if constexpr (kHasFields<T>) {
      SequenceSizeCheck inner{"", name + ".", ranges};
      FieldsOf<T>::Visit(inner, v);
      error = inner.error;
    } else if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
      if (ranges) InRange(name, static_cast<double>(v), rule);
    }
  }
  // A number against its Range, unless it is the value that stands for the message's default
  // (DefaultWhenZero, DefaultWhenNonPositive: what the IDL reader left for "not set").
  void InRange(const std::string& name, double v, const FieldRule& rule) {
    if (!std::isfinite(rule.lo) && !std::isfinite(rule.hi)) return;
    if ((rule.default_when_zero && v == 0) || (rule.default_when_non_positive && v <= 0)) return;
    if (v >= rule.lo && v <= rule.hi) return;
    error = name + " must be " +
            (rule.explain ? std::string(rule.explain)
                          : "in [" + RangeText(rule.lo) + ", " + RangeText(rule.hi) + "]") +
            ", got " + RangeText(v);
  }
  bool Fits(const std::string& name, size_t n, const FieldRule& rule) {
    if (n <= static_cast<size_t>(rule.max_size)) return true;
    error = name + " has " + std::to_string(n) + " entries, more than its maximum of " + std::to_string(rule.max_size);
    return false;
  }
};

/// OK, or the first field of request `m` that breaks its declared rules: a sequence longer than
/// its maximum, a number outside its Range. The rules the JSON reader applies while it reads,
/// applied to the message itself, so a request that came over DDS is held to them too.
template <typename Msg>
Status CheckRequestRules(const Msg& m) {
  if constexpr (kHasFields<Msg>) {
    SequenceSizeCheck check;
    check.ranges = true;
    FieldsOf<Msg>::Visit(check, m);
    if (!check.error.empty()) return Error{"request " + check.error};
  }
  return Status();
}

/// OK, or the first sequence of `m` longer than its declared maximum ("grid.data has 4000001
/// entries, more than its maximum of 4000000"). Types without declared fields have no sequences
/// to check here (their hand-written conversions check their own).
template <typename Msg>
Status CheckSequenceSizes(const Msg& m) {
  if constexpr (kHasFields<Msg>) {
    SequenceSizeCheck check;
    FieldsOf<Msg>::Visit(check, m);
    if (!check.error.empty()) return Error{check.error};
  }
  return Status();
}

}  // namespace cairn::services::detail
