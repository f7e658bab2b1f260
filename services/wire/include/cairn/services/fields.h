#pragma once
// A message's fields, declared once (Drake's `Serialize(Archive*)` + `DRAKE_NVP` idea). One
// declaration beside the struct drives its JSON reader and writer (services/wire/src/detail/
// fields_json.h) and its IDL conversion in both directions (detail/fields_idl.h):
//
//   struct GinvRequestMsg { std::string id; Eigen::MatrixXd matrix; ... };
//   CAIRN_FIELDS(GinvRequestMsg) {
//     CAIRN_FIELD(id);
//     CAIRN_FIELD(matrix, Required());
//     CAIRN_FIELD(metric_domain);  // std::optional: absent in JSON, empty in IDL
//   }
//
// The JSON key is the field's name; the IDL member has the same name unless CAIRN_FIELD_IDL says
// otherwise. Rules (Required, Range, Size, ...) say how a field is read and written. A type that
// needs its own form (a DH table whose entries may be names) keeps a hand-written codec; the
// archives use it wherever that type appears.
//
// This header is light on purpose (no JSON, no Fast DDS): message headers include it.
#include <array>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "cairn/common/result.h"

namespace cairn::services {

/// How one field is read and written. Combine with `|`: `Required() | Range(1, 1000)`.
struct FieldRule {
  bool required = false;  // JSON: a missing key is an error ("missing field matrix")
  double lo = -std::numeric_limits<double>::infinity();  // numbers: the JSON value's range
  double hi = std::numeric_limits<double>::infinity();
  int size = 0;           // arrays and vectors: exactly this many entries (0: any)
  int max_size = 100000;  // arrays and vectors: at most this many
  int element_max_size = 100000;  // a vector of vectors: each inner one at most this many
  bool default_when_zero = false;  // IDL: 0 or "" means "the message's default" (see the IDL comments)
  bool default_when_non_positive = false;  // IDL: <= 0 means "the message's default"
  const char* explain = nullptr;  // JSON: "<field> must be <explain>, got ..." instead of the generic text
  bool written = true;    // JSON writer: false leaves the field out of this reply
  bool omit_empty = false;  // JSON writer: an empty array or string is left out
  bool json_flat = false;   // JSON: the field's own fields sit in the parent object
  bool idl_flat = false;    // IDL: the field's own fields sit in the parent IDL struct
  bool always = false;      // JSON reply: written even when the status is not OK
  bool has_idl_absent = false;  // IDL writer: an absent optional is written as `idl_absent`
  double idl_absent = 0;
  const char* idl = nullptr;  // the IDL member's name (set by the field macros; none: JSON only or flat)

  FieldRule operator|(const FieldRule& o) const {
    const FieldRule d;
    FieldRule r = *this;
    // Each member `o` sets (differs from the default) wins.
    auto take = [&](auto FieldRule::*m) {
      if (o.*m != d.*m) r.*m = o.*m;
    };
    take(&FieldRule::required), take(&FieldRule::lo), take(&FieldRule::hi), take(&FieldRule::size);
    take(&FieldRule::max_size), take(&FieldRule::default_when_zero), take(&FieldRule::default_when_non_positive);
    take(&FieldRule::element_max_size);
    take(&FieldRule::explain), take(&FieldRule::written), take(&FieldRule::omit_empty);
    take(&FieldRule::json_flat), take(&FieldRule::idl_flat), take(&FieldRule::always), take(&FieldRule::idl);
    if (o.has_idl_absent) r.has_idl_absent = true, r.idl_absent = o.idl_absent;
    return r;
  }
};

inline FieldRule Required() { FieldRule r; r.required = true; return r; }
inline FieldRule Range(double lo, double hi) { FieldRule r; r.lo = lo; r.hi = hi; return r; }
inline FieldRule Size(int n) { FieldRule r; r.size = n; return r; }
inline FieldRule MaxSize(int n) { FieldRule r; r.max_size = n; return r; }
/// A vector of vectors (craters of vertices): each inner vector at most `n` entries.
inline FieldRule ElementMaxSize(int n) { FieldRule r; r.element_max_size = n; return r; }
inline FieldRule DefaultWhenZero() { FieldRule r; r.default_when_zero = true; return r; }
inline FieldRule DefaultWhenNonPositive() { FieldRule r; r.default_when_non_positive = true; return r; }
/// The JSON error's wording: "deadline_ms must be <text>, got 0.5".
inline FieldRule Explain(const char* text) { FieldRule r; r.explain = text; return r; }
/// JSON writer: the field appears only when `condition` holds (evaluated on the message written).
inline FieldRule WrittenIf(bool condition) { FieldRule r; r.written = condition; return r; }
inline FieldRule OmitEmpty() { FieldRule r; r.omit_empty = true; return r; }
inline FieldRule Flat() { FieldRule r; r.json_flat = r.idl_flat = true; return r; }
inline FieldRule IdlFlat() { FieldRule r; r.idl_flat = true; return r; }
/// JSON: the field's own fields sit in the parent object (the IDL keeps a member of its own).
inline FieldRule JsonFlat() { FieldRule r; r.json_flat = true; return r; }
/// IDL writer: an absent optional number goes on the wire as `value` (the IDL's "< 0: default";
/// read it back with CAIRN_FIELD_IDL_PRESENT_IF).
inline FieldRule IdlAbsentAs(double value) { FieldRule r; r.has_idl_absent = true; r.idl_absent = value; return r; }
/// The IDL member a field maps to (the field macros set it; a test reads proto/cairn.idl against it).
inline FieldRule IdlMember(const char* name) { FieldRule r; r.idl = name; return r; }
/// A reply field written whatever the status (the ids of the failing constraints, say).
inline FieldRule Always() { FieldRule r; r.always = true; return r; }

namespace detail {
// Shapes the JSON and IDL archives tell apart.
template <typename T>
struct IsOptional : std::false_type {};
template <typename T>
struct IsOptional<std::optional<T>> : std::true_type {};
template <typename T>
struct IsStdVector : std::false_type {};
template <typename T, typename A>
struct IsStdVector<std::vector<T, A>> : std::true_type {};
template <typename T>
struct IsStdArray : std::false_type {};
template <typename T, size_t N>
struct IsStdArray<std::array<T, N>> : std::true_type {};
}  // namespace detail

namespace detail {
struct NotAnIdlType {};
// A CAIRN_FIELD_JSON_ONLY accessor takes anything and returns nothing; the others need an IDL
// struct (their return types name its members).
template <typename Get, typename = void>
struct IsJsonOnlyAccessor : std::false_type {};
template <typename Get>
struct IsJsonOnlyAccessor<Get, std::enable_if_t<std::is_invocable_v<Get, NotAnIdlType&>>>
    : std::is_void<std::invoke_result_t<Get, NotAnIdlType&>> {};
}  // namespace detail

/// Specialised by CAIRN_FIELDS for every declared type.
template <typename T>
struct FieldsOf {
  static constexpr bool kDeclared = false;
};

template <typename T>
inline constexpr bool kHasFields = FieldsOf<std::remove_cv_t<T>>::kDeclared;

/// A declared message whose JSON form is still hand-written (Parse<Stem>Request /
/// <Stem>ReplyToJson): its fields drive only the IDL conversion. CAIRN_JSON_HAND_WRITTEN(Type).
template <typename T>
struct HandWrittenJson : std::false_type {};
template <typename T>
inline constexpr bool kJsonFromFields = kHasFields<T> && !HandWrittenJson<std::remove_cv_t<T>>::value;

/// JSON forms of the query messages whose fields are declared: the request reader (unknown keys
/// are errors naming the nearest known one; `out->id` is kept for the error reply even when the
/// rest fails), the request writer (with `"type"`), and the reply writer (id, status, message;
/// the other fields only when the status is OK unless marked Always()). Defined and instantiated
/// for every query of CAIRN_QUERIES in services/wire/src/fields_json.cc.
template <typename Msg>
Status ParseRequestFields(std::string_view json_text, Msg* out);
template <typename Msg>
std::string RequestFieldsToJson(const Msg& request, std::string_view type, int indent = -1);
template <typename Msg>
std::string ReplyFieldsToJson(const Msg& reply, int indent = 2);

}  // namespace cairn::services

namespace cairn::services {
/// The JSON-only fields of a declared message that a request sets (a non-empty string or array):
/// they never reach cairnd (no IDL member), so a `--server` client refuses them instead of
/// dropping them (a path's `"map": "out/world.bt"` used to be ignored without a word).
namespace detail {
struct JsonOnlyFinder {
  std::vector<std::string>* names;
  template <typename T, typename Get, typename Has>
  void operator()(const char* key, const T& v, Get&&, Has&&, const FieldRule&) {
    if constexpr (IsJsonOnlyAccessor<std::decay_t<Get>>::value) {
      if constexpr (IsStdVector<T>::value || std::is_same_v<T, std::string>)
        if (!v.empty()) names->push_back(key);
    }
  }
};
}  // namespace detail

template <typename Msg>
std::vector<std::string> JsonOnlyFieldsSet(const Msg& m) {
  std::vector<std::string> names;
  if constexpr (kHasFields<Msg>) {
    detail::JsonOnlyFinder finder{&names};
    FieldsOf<Msg>::Visit(finder, m);
  }
  return names;
}
}  // namespace cairn::services

#define CAIRN_JSON_HAND_WRITTEN(Type) \
  template <>                         \
  struct HandWrittenJson<Type> : std::true_type {}

/// Opens the field list of `Type` (at namespace cairn::services scope); the body lists
/// CAIRN_FIELD lines. `archive` and `self` are the names the field macros use.
#define CAIRN_FIELDS(Type)                                          \
  template <>                                                       \
  struct FieldsOf<Type> {                                           \
    static constexpr bool kDeclared = true;                         \
    template <typename Archive, typename Self>                      \
    static void Visit(Archive& archive, Self& self);                \
  };                                                                \
  template <typename Archive, typename Self>                        \
  void FieldsOf<Type>::Visit([[maybe_unused]] Archive& archive, [[maybe_unused]] Self& self)

/// JSON key `key`, C++ member `member` (a member path like `query.start` is fine), IDL member
/// `idl`, and the rules. The IDL accessors are generic lambdas, so they are compiled only by the
/// IDL archives; `has_<idl>` (a boolean beside an optional field) is used when the IDL has one.
#define CAIRN_FIELD_IDL(key, member, idl, ...)                                              \
  archive(#key, self.member, [](auto& m) -> decltype(m.idl()) { return m.idl(); },          \
          [](auto& m) -> decltype(m.has_##idl()) { return m.has_##idl(); },                 \
          ::cairn::services::IdlMember(#idl) | ::cairn::services::FieldRule{__VA_ARGS__})
/// JSON key and IDL member `key` for C++ member `member`.
#define CAIRN_FIELD_AT(key, member, ...) CAIRN_FIELD_IDL(key, member, key, __VA_ARGS__)
/// JSON key, C++ member and IDL member all `name`.
#define CAIRN_FIELD(name, ...) CAIRN_FIELD_IDL(name, name, name, __VA_ARGS__)
/// The three fields every reply starts with.
#define CAIRN_REPLY_HEADER_FIELDS() \
  CAIRN_FIELD(id);                  \
  CAIRN_FIELD(status);              \
  CAIRN_FIELD(message)

/// Named JSON codec functions of a query whose messages are declared, for callers that want a
/// name rather than the registry: Parse<Stem>Request and <Stem>ReplyToJson.
#define CAIRN_NAMED_JSON_CODECS(Stem)                                                                \
  inline Status Parse##Stem##Request(std::string_view json, Stem##RequestMsg* out) {                 \
    return ParseRequestFields(json, out);                                                            \
  }                                                                                                  \
  inline std::string Stem##ReplyToJson(const Stem##ReplyMsg& reply) { return ReplyFieldsToJson(reply); }

/// A JSON-only field (the IDL has no such member, e.g. an embedded query's map file name).
#define CAIRN_FIELD_JSON_ONLY(name, ...)                                            \
  archive(#name, self.name, [](auto&) {}, [](auto&) {},                              \
          ::cairn::services::FieldRule{} | ::cairn::services::FieldRule{__VA_ARGS__})
/// A field whose presence in the IDL is a condition on other members (`m` is the IDL struct): an
/// optional pose given unless `has_trajectory`, or a height band that is "not set" when both
/// ends are 0. When the condition is false the message keeps its default.
#define CAIRN_FIELD_IDL_PRESENT_IF(name, condition, ...)                                      \
  archive(#name, self.name, [](auto& m) -> decltype(m.name()) { return m.name(); },            \
          [](auto& m) -> bool { return condition; },                                           \
          ::cairn::services::IdlMember(#name) | ::cairn::services::FieldRule{__VA_ARGS__})
/// A struct whose own fields sit in the parent (JSON object and IDL struct), e.g. a reply's
/// `prediction` whose position, velocity, ... are the reply's.
#define CAIRN_FIELD_FLAT(member, ...)                                                              \
  archive(#member, self.member, [](auto& m) -> decltype(m) { return m; }, [](auto&) {},            \
          ::cairn::services::Flat() | ::cairn::services::FieldRule{__VA_ARGS__})
/// An optional struct that is an object of its own in JSON and whose fields sit in the parent IDL
/// struct, present there when the boolean member `flag` is true (predict_intercept's arm).
#define CAIRN_FIELD_IDL_FLAT_IF(key, member, flag, ...)                                            \
  archive(#key, self.member, [](auto& m) -> decltype(m) { return m; },                             \
          [](auto& m) -> decltype(m.flag()) { return m.flag(); },                                  \
          ::cairn::services::IdlFlat() | ::cairn::services::IdlMember(#flag) |                     \
              ::cairn::services::FieldRule{__VA_ARGS__})
/// A struct that is an object of its own in JSON but whose fields sit in the parent IDL struct.
#define CAIRN_FIELD_IDL_FLAT(key, member, ...)                                                     \
  archive(#key, self.member, [](auto& m) -> decltype(m) { return m; }, [](auto&) {},               \
          ::cairn::services::IdlFlat() | ::cairn::services::FieldRule{__VA_ARGS__})
