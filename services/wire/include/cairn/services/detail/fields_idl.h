#pragma once
// Internal to services/: the IDL archives of declared fields (cairn/services/fields.h): message
// -> fastddsgen type and back, member by member. Optional fields use the IDL's `has_<name>` flag
// when it has one, otherwise an empty IDL value (matrix, sequence, string) means "absent".
// A type with a hand-written conversion (ToIdl/FromIdl overloads in idl_conversions.h) keeps it.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "cairn/services/detail/idl_conversions.h"
#include "cairn/services/field_checks.h"
#include "cairn/services/fields.h"

namespace cairn::services::detail {

/// True when `Has` (the `has_<name>` accessor lambda) compiles for IDL type `Idl`.
template <typename Has, typename Idl, typename = void>
struct IdlHasFlag : std::false_type {};
template <typename Has, typename Idl>
struct IdlHasFlag<Has, Idl, std::enable_if_t<!std::is_void_v<std::invoke_result_t<Has, Idl&>>>> : std::true_type {};

template <typename T, typename U>
void PutIdl(const T& v, U& out);
template <typename U, typename T>
void TakeIdl(const U& in, T& v);

template <typename Idl>
struct IdlWriter {
  Idl& idl;
  template <typename T, typename Get, typename Has>
  void operator()(const char*, const T& v, Get&& get, Has&& has, const FieldRule& rule) {
    if constexpr (std::is_void_v<std::invoke_result_t<Get, Idl&>>) {
      return;  // a JSON-only field
    } else if constexpr (IsOptional<T>::value) {
      if constexpr (IdlHasFlag<Has, Idl>::value) {
        using Flag = std::invoke_result_t<Has, Idl&>;
        if constexpr (std::is_lvalue_reference_v<Flag> && !std::is_const_v<std::remove_reference_t<Flag>>)
          has(idl) = v.has_value();  // a has_<name> member; a condition on other members is only read
      }
      if (v) {
        PutIdl(*v, get(idl));
      } else if (rule.has_idl_absent) {
        if constexpr (std::is_arithmetic_v<typename T::value_type>)
          PutIdl(static_cast<typename T::value_type>(rule.idl_absent), get(idl));
      }
    } else {
      // Sequences go out whole: a writer never truncates. Senders check them against their
      // declared maxima first (CheckSequenceSizes), so an oversized reply is an error reply.
      PutIdl(v, get(idl));
    }
  }
};

template <typename U>
bool IdlEmpty(const U& in) {
  if constexpr (std::is_same_v<U, proto::DenseMatrix>) return in.rows() == 0 && in.cols() == 0 && in.data().empty();
  else if constexpr (IsStdVector<U>::value || std::is_same_v<U, std::string>) return in.empty();
  else return false;
}

template <typename U>
bool IdlZero(const U& in) {
  if constexpr (std::is_arithmetic_v<U>) return in == 0;
  else if constexpr (std::is_same_v<U, std::string>) return in.empty();
  else return false;
}
template <typename U>
bool IdlNonPositive(const U& in) {
  if constexpr (std::is_arithmetic_v<U>) return in <= 0;  // the IDL comments' "<= 0: default"
  else return IdlZero(in);
}

template <typename Idl>
struct IdlReader {
  const Idl& idl;
  template <typename T, typename Get, typename Has>
  void operator()(const char*, T& v, Get&& get, Has&& has, const FieldRule& rule) {
    if constexpr (std::is_void_v<std::invoke_result_t<Get, const Idl&>>) {
      return;  // a JSON-only field
    } else {
      Read(v, get(idl), has, rule);
    }
  }
  template <typename T, typename In, typename Has>
  void Read(T& v, const In& in, Has&& has, const FieldRule& rule) {
    if constexpr (IsOptional<T>::value) {
      bool present;
      if constexpr (IdlHasFlag<Has, const Idl>::value) present = has(idl);
      else present = !IdlEmpty(in);
      if (!present) {
        v.reset();
        return;
      }
      v.emplace();
      TakeIdl(in, *v);
    } else {
      if constexpr (IdlHasFlag<Has, const Idl>::value)
        if (!has(idl)) return;  // "not set" on the wire: keep the default
      if (rule.default_when_zero && IdlZero(in)) return;
      if (rule.default_when_non_positive && IdlNonPositive(in)) return;
      TakeIdl(in, v);
    }
  }
};

/// True when a hand-written ToIdl(const T&) yields U (idl_conversions.h); it wins over fields.
template <typename T, typename U, typename = void>
struct HandWrittenToIdl : std::false_type {};
template <typename T, typename U>
struct HandWrittenToIdl<T, U, std::enable_if_t<std::is_same_v<decltype(ToIdl(std::declval<const T&>())), U>>>
    : std::true_type {};
template <typename U, typename T, typename = void>
struct HandWrittenFromIdl : std::false_type {};
template <typename U, typename T>
struct HandWrittenFromIdl<U, T, std::enable_if_t<std::is_same_v<decltype(FromIdl(std::declval<const U&>())), T>>>
    : std::true_type {};

template <typename T, typename U>
void PutIdl(const T& v, U& out) {
  if constexpr (HandWrittenToIdl<T, U>::value) {
    out = ToIdl(v);
  } else if constexpr (kHasFields<T>) {
    IdlWriter<U> writer{out};
    FieldsOf<T>::Visit(writer, v);
  } else if constexpr (std::is_enum_v<T> && std::is_enum_v<U>) {
    out = static_cast<U>(static_cast<int>(v));
  } else if constexpr (std::is_arithmetic_v<T> && std::is_arithmetic_v<U>) {
    out = static_cast<U>(v);
  } else if constexpr (std::is_same_v<T, std::string>) {
    out = v;
  } else if constexpr (std::is_same_v<U, proto::Vec3>) {
    out = ToIdl(Eigen::Vector3d(v));
  } else if constexpr (std::is_same_v<U, proto::Point2>) {
    out.x(v.x());
    out.y(v.y());
  } else if constexpr (std::is_same_v<U, proto::DenseMatrix> && IsStdVector<T>::value) {
    // A sequence of vectors (state_transfer's inputs) as the rows of one matrix; every vector a
    // handler writes has the same length, and a shorter one would read back NaN-padded.
    Eigen::Index cols = 0;
    for (const auto& row : v) cols = std::max(cols, row.size());
    Eigen::MatrixXd m = Eigen::MatrixXd::Constant(static_cast<Eigen::Index>(v.size()), cols, std::nan(""));
    for (size_t i = 0; i < v.size(); ++i) m.row(static_cast<Eigen::Index>(i)).head(v[i].size()) = v[i].transpose();
    out = ToIdl(m);
  } else if constexpr (std::is_same_v<U, proto::DenseMatrix>) {
    out = ToIdl(Eigen::MatrixXd(v));
  } else if constexpr (IsStdVector<U>::value && std::is_base_of_v<Eigen::EigenBase<T>, T>) {
    out.assign(v.data(), v.data() + v.size());
  } else if constexpr ((IsStdVector<T>::value || IsStdArray<T>::value) && IsStdVector<U>::value) {
    out.clear();
    out.reserve(v.size());
    for (const auto& e : v) {
      typename U::value_type x{};
      PutIdl(e, x);
      out.push_back(std::move(x));
    }
  } else {
    out = ToIdl(v);  // a hand-written conversion
  }
}

template <typename U, typename T>
void TakeIdl(const U& in, T& v) {
  if constexpr (HandWrittenFromIdl<U, T>::value) {
    v = FromIdl(in);
  } else if constexpr (kHasFields<T>) {
    IdlReader<U> reader{in};
    FieldsOf<T>::Visit(reader, v);
  } else if constexpr (std::is_enum_v<T> && std::is_enum_v<U>) {
    v = static_cast<T>(static_cast<int>(in));
  } else if constexpr (std::is_arithmetic_v<T> && std::is_arithmetic_v<U>) {
    v = static_cast<T>(in);
  } else if constexpr (std::is_same_v<T, std::string>) {
    v = in;
  } else if constexpr (std::is_same_v<U, proto::Vec3>) {
    v = FromIdl(in);
  } else if constexpr (std::is_same_v<U, proto::Point2>) {
    v = T(in.x(), in.y());
  } else if constexpr (std::is_same_v<U, proto::DenseMatrix> && IsStdVector<T>::value) {
    const Eigen::MatrixXd m = FromIdl(in);
    v.clear();
    for (Eigen::Index i = 0; i < m.rows(); ++i) v.push_back(m.row(i).transpose());
  } else if constexpr (std::is_same_v<U, proto::DenseMatrix>) {
    const Eigen::MatrixXd m = FromIdl(in);  // empty when data does not match rows x cols
    if constexpr (T::RowsAtCompileTime > 0 || T::ColsAtCompileTime > 0) {
      if (m.rows() == v.rows() && m.cols() == v.cols()) v = m;
    } else {
      v = m;
    }
  } else if constexpr (IsStdVector<U>::value && std::is_base_of_v<Eigen::EigenBase<T>, T>) {
    if constexpr (T::RowsAtCompileTime > 0) {
      // A sequence of the wrong length cannot be rejected by type here: it becomes NaN, which
      // the handler refuses with a message.
      for (int i = 0; i < T::RowsAtCompileTime; ++i)
        v[i] = static_cast<long>(in.size()) == T::RowsAtCompileTime ? in[i] : std::nan("");
    } else {
      v = in.empty() ? T() : T(Eigen::Map<const Eigen::VectorXd>(in.data(), in.size()));
    }
  } else if constexpr (IsStdArray<T>::value && IsStdVector<U>::value) {
    if (in.size() == v.size())
      for (size_t i = 0; i < v.size(); ++i) TakeIdl(in[i], v[i]);
  } else if constexpr (IsStdVector<T>::value && IsStdVector<U>::value) {
    v.clear();
    v.reserve(in.size());
    for (const auto& x : in) {
      typename T::value_type e{};
      TakeIdl(x, e);
      v.push_back(std::move(e));
    }
  } else {
    v = FromIdl(in);  // a hand-written conversion
  }
}

/// Message -> IDL and back for a declared message.
template <typename Idl, typename Msg>
Idl FieldsToIdl(const Msg& m) {
  Idl out;
  PutIdl(m, out);
  return out;
}
template <typename Msg, typename Idl>
Msg FieldsFromIdl(const Idl& in) {
  Msg m;
  TakeIdl(in, m);
  return m;
}

}  // namespace cairn::services::detail
