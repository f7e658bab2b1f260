#pragma once
// Cairn's one way of saying "this could not be done, and why" (absl::Status / OMPL PlannerStatus
// habit): an expected failure is a returned value, never an exception and never an out-parameter.
//   Status     ok, or an Error;            `if (Status s = Check(x); !s.ok()) ... s.message()`
//   Result<T>  a T, or an Error;           `Result<Cloud> r = Read(path); if (!r) ... r.message()`
// Messages name the input at full precision (FCL's habit), so a failure can be reproduced from a
// log line alone. Header-only; every module may include it (scripts/check_layers).
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>

namespace cairn {

/// Why something could not be done.
struct Error {
  std::string message;
};

/// Ok, or an Error. Deliberately has no operator bool: `if (status)` would read both ways.
class [[nodiscard]] Status {
 public:
  Status() = default;                                          // ok
  Status(Error error) : error_(std::move(error.message)) {}    // NOLINT: implicit, `return Error{...}`
  bool ok() const { return !error_.has_value(); }
  /// The error's message; empty when ok.
  const std::string& message() const {
    static const std::string kNone;
    return error_ ? *error_ : kNone;
  }
  /// The error (precondition: !ok()); for passing a failure up unchanged.
  Error error() const { return Error{message()}; }

 private:
  std::optional<std::string> error_;
};

/// A value or an Error (what `std::optional<T>` + `std::string* error` used to say in two places).
namespace detail {
template <typename U>
inline constexpr bool kIsUniquePtr = false;
template <typename U, typename D>
inline constexpr bool kIsUniquePtr<std::unique_ptr<U, D>> = true;
}  // namespace detail

template <typename T>
class [[nodiscard]] Result {
  static constexpr bool kOwnsPointer = detail::kIsUniquePtr<T>;

 public:
  Result(T value) : v_(std::move(value)) {}      // NOLINT: implicit, like std::optional
  Result(Error error) : v_(std::move(error)) {}  // NOLINT
  explicit operator bool() const { return v_.index() == 0; }
  bool ok() const { return v_.index() == 0; }
  const T& value() const& { return std::get<0>(v_); }
  T& value() & { return std::get<0>(v_); }
  T&& value() && { return std::get<0>(std::move(v_)); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  T&& operator*() && { return std::get<0>(std::move(v_)); }
  /// `->` reaches the object; for a Result<std::unique_ptr<X>> it reaches the X (as a factory's
  /// `auto client = DdsClient::Create(config); client->Call(...)` reads).
  auto operator->() const {
    if constexpr (kOwnsPointer) return value().get();
    else return &value();
  }
  auto operator->() {
    if constexpr (kOwnsPointer) return value().get();
    else return &value();
  }
  /// The error's message; empty when the result holds a value.
  const std::string& message() const {
    static const std::string kNone;
    return v_.index() == 1 ? std::get<1>(v_).message : kNone;
  }
  /// The error (precondition: !ok()); for passing a failure up unchanged.
  Error error() const { return Error{message()}; }

 private:
  std::variant<T, Error> v_;
};

}  // namespace cairn

/// Returns the Error of a failed Status or Result from the enclosing function (which returns a
/// Status or a Result<U>).
#define CAIRN_RETURN_IF_ERROR(expr)                                  \
  do {                                                               \
    if (auto cairn_status_ = (expr); !cairn_status_.ok()) {          \
      return cairn_status_.error();                                  \
    }                                                                \
  } while (false)
