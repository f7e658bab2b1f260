// proto/cairn.idl read as text against every declared message (CAIRN_FIELDS), field by field: each
// IDL member of a query's request and reply is a declared field and each declared field (but the
// JSON-only ones) is an IDL member, through nested and flattened structs. The IDL conversion
// compiles only for members that exist; this catches the other direction, a member that the IDL
// has and the declarations forgot (it would never be read or written).
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cairn/services/detail/query_idl.h"
#include "cairn/services/query_registry.h"

namespace cairn::services {
namespace {

// struct name -> (member name -> member type), comments stripped.
using IdlStructs = std::map<std::string, std::map<std::string, std::string>>;

IdlStructs ReadIdl(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  std::string s = std::regex_replace(text.str(), std::regex(R"(//[^\n]*)"), "");
  s = std::regex_replace(s, std::regex(R"(/\*[\s\S]*?\*/)"), "");
  IdlStructs out;
  const std::regex structure(R"(struct\s+(\w+)\s*\{([^}]*)\})");
  const std::regex member(R"(^\s*(.+?)\s+(\w+)\s*(\[[^\]]*\])?\s*$)");
  for (std::sregex_iterator it(s.begin(), s.end(), structure), end; it != end; ++it) {
    auto& members = out[(*it)[1]];
    std::stringstream body((*it)[2].str());
    std::string decl;
    while (std::getline(body, decl, ';')) {
      std::smatch m;
      if (std::regex_match(decl, m, member)) members[m[2]] = m[1];
    }
  }
  return out;
}

// The struct a member's type names: sequence<Point2, 100> -> Point2, cairn::proto::X -> X.
std::string StructOf(std::string type) {
  std::smatch m;
  if (std::regex_search(type, m, std::regex(R"(sequence\s*<\s*([\w:]+))"))) type = m[1];
  const size_t colon = type.rfind("::");
  return colon == std::string::npos ? type : type.substr(colon + 2);
}

template <typename T>
struct ElementOf {
  using type = T;
};
template <typename T>
struct ElementOf<std::optional<T>> : ElementOf<T> {};
// One level of sequence only: a vector of vectors (craters of vertices) is the IDL's sequence of a
// wrapper struct (Polygon2), converted by hand.
template <typename T, typename A>
struct ElementOf<std::vector<T, A>> {
  using type = T;
};
template <typename T, size_t N>
struct ElementOf<std::array<T, N>> {
  using type = T;
};

struct Member {
  std::string idl;
  bool optional = false;
  std::function<void(const IdlStructs&, const std::string&, const std::string&)> nested;  // declared type
};

template <typename Msg>
void CheckStruct(const IdlStructs& idl, const std::string& name, const std::string& where);

struct MemberCollector {
  std::vector<Member>* out;
  template <typename T, typename Get, typename Has>
  void operator()(const char* key, const T&, Get&&, Has&&, const FieldRule& rule) {
    if constexpr (detail::IsJsonOnlyAccessor<std::decay_t<Get>>::value) {
      return;  // no IDL member
    } else {
      using E = typename ElementOf<T>::type;
      if (rule.idl_flat) {  // its fields are the parent's members (and its presence flag, if any)
        if (detail::IsOptional<T>::value && rule.idl) out->push_back(Member{rule.idl, false, nullptr});
        if constexpr (kHasFields<E>) {
          E e{};
          FieldsOf<E>::Visit(*this, e);
        }
        return;
      }
      Member m{rule.idl ? rule.idl : key, detail::IsOptional<T>::value, nullptr};
      if constexpr (kHasFields<E>)
        m.nested = [](const IdlStructs& idl, const std::string& type, const std::string& where) {
          CheckStruct<E>(idl, type, where);
        };
      out->push_back(std::move(m));
    }
  }
};

template <typename Msg>
void CheckStruct(const IdlStructs& idl, const std::string& name, const std::string& where) {
  auto it = idl.find(name);
  ASSERT_NE(it, idl.end()) << where << ": proto/cairn.idl has no struct " << name;
  std::vector<Member> declared;
  MemberCollector collect{&declared};
  Msg m{};
  FieldsOf<Msg>::Visit(collect, m);
  std::set<std::string> in_idl, in_fields;
  for (const auto& [member, type] : it->second) in_idl.insert(member);
  for (const auto& d : declared) {
    in_fields.insert(d.idl);
    if (d.optional) in_fields.insert("has_" + d.idl);  // the IDL's presence flag, when it has one
  }
  for (const auto& member : in_idl)
    EXPECT_TRUE(in_fields.count(member)) << where << ": IDL member " << name << "." << member << " is not a declared field";
  for (const auto& field : in_fields)
    EXPECT_TRUE(in_idl.count(field) || field.rfind("has_", 0) == 0) << where << ": declared field " << field << " is not a member of IDL " << name;
  for (const auto& d : declared) {
    if (!d.nested || !it->second.count(d.idl)) continue;
    const std::string type = StructOf(it->second.at(d.idl));
    if (idl.count(type)) d.nested(idl, type, where + "." + d.idl);
  }
}

// "cairn::proto::PathRequest" -> "PathRequest"
template <typename PubSub>
std::string IdlNameOf() {
  const std::string full = PubSub().getName();
  const size_t colon = full.rfind("::");
  return colon == std::string::npos ? full : full.substr(colon + 2);
}

TEST(IdlFields, EveryDeclaredQueryMessageMatchesProtoCairnIdlFieldByField) {
  const IdlStructs idl = ReadIdl(std::string(CAIRN_SOURCE_DIR) + "/proto/cairn.idl");
  ASSERT_GT(idl.size(), 30u) << "proto/cairn.idl read as " << idl.size() << " structs";
  int checked = 0;
  std::vector<std::string> hand_written;
  ForEachQuery([&](auto q) {
    using Q = decltype(q);
    using Idl = detail::QueryIdl<Q>;
    const auto check = [&](auto message, const std::string& idl_name) {
      using Msg = decltype(message);
      if constexpr (kHasFields<Msg>) {
        CheckStruct<Msg>(idl, idl_name, std::string(Q::kName) + " " + idl_name);
        ++checked;
      } else {
        hand_written.push_back(idl_name);
      }
    };
    check(typename Q::Request{}, IdlNameOf<typename Idl::RequestPubSub>());
    check(typename Q::Reply{}, IdlNameOf<typename Idl::ReplyPubSub>());
  });
  std::string list;
  for (const auto& h : hand_written) list += " " + h;
  std::printf("%d query messages checked against proto/cairn.idl; hand-written IDL conversions:%s\n", checked,
              list.empty() ? " none" : list.c_str());
  EXPECT_GE(checked, 24);
}

// The check itself can fail: a struct that gains a member the declarations do not have.
TEST(IdlFields, AnIdlMemberWithoutADeclaredFieldIsFound) {
  IdlStructs idl = ReadIdl(std::string(CAIRN_SOURCE_DIR) + "/proto/cairn.idl");
  ASSERT_TRUE(idl.count("PathRequest"));
  idl["PathRequest"]["forgotten"] = "double";
  ::testing::TestPartResultArray failures;
  {
    ::testing::ScopedFakeTestPartResultReporter reporter(::testing::ScopedFakeTestPartResultReporter::INTERCEPT_ONLY_CURRENT_THREAD,
                                                         &failures);
    CheckStruct<PathRequestMsg>(idl, "PathRequest", "path");
  }
  ASSERT_EQ(failures.size(), 1);
  EXPECT_NE(std::string(failures.GetTestPartResult(0).message()).find("PathRequest.forgotten"), std::string::npos);
}

}  // namespace
}  // namespace cairn::services
