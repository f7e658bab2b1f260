// Every sequence of every registered query message, at its declared maximum and one past it:
// at the maximum it passes the size check and survives the wire (Fast DDS's own serializer, both
// ways) whole; one past it the check refuses it, naming the field. Before the check existed the
// IDL writer cut every sequence to 100,000 entries and said nothing (a 1320 x 510 slice arrived
// with 100,000 cells and status OK).
#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>

#include <string>

#include "cairn/services/detail/query_idl.h"
#include "cairn/services/query_registry.h"

namespace cairn::services {
namespace {

using detail::IsOptional;
using detail::IsStdVector;

// Sets the `target`-th resizable sequence field (in visiting order, flat structs' fields
// included) to `n` default entries; reports its name and maximum. Counts them all in `index`.
struct ResizeNth {
  int target;
  size_t n;
  int index = 0;
  std::string name;
  int max_size = 0;
  template <typename T, typename Get, typename Has>
  void operator()(const char* key, T& v, Get&&, Has&&, const FieldRule& rule) {
    Visit(key, v, rule);
  }
  template <typename T>
  void Visit(const char* key, T& v, const FieldRule& rule) {
    if constexpr (IsOptional<T>::value) {
      using V = typename T::value_type;
      if constexpr (IsStdVector<V>::value || kDynamicEigenVector<V>) {
        if (index == target) {
          v.emplace();
          Visit(key, *v, rule);
        } else {
          ++index;
        }
      }
    } else if constexpr (IsStdVector<T>::value) {
      if (index++ == target) Take(key, rule), v.assign(n, Blank<typename T::value_type>());
    } else if constexpr (kDynamicEigenVector<T>) {
      if (index++ == target) Take(key, rule), v = T::Zero(static_cast<Eigen::Index>(n));
    } else if constexpr (kHasFields<T>) {
      if (rule.json_flat || rule.idl_flat) FieldsOf<T>::Visit(*this, v);
    }
  }
  // A default entry (Eigen's fixed-size types are left uninitialised by {}).
  template <typename E>
  static E Blank() {
    if constexpr (std::is_base_of_v<Eigen::EigenBase<E>, E>) {
      // A dynamic one holds one entry: state_transfer's inputs are the rows of one matrix, and a
      // matrix of zero-length rows is empty on the wire.
      if constexpr (E::SizeAtCompileTime != Eigen::Dynamic) return E::Zero();
      else if constexpr (E::ColsAtCompileTime == 1) return E::Zero(1);
      else return E::Zero(1, 1);
    } else {
      return E{};
    }
  }
  void Take(const char* key, const FieldRule& rule) {
    name = key;
    max_size = rule.max_size;
  }
  template <typename T>
  static constexpr bool IsDynamicEigenVector() {
    if constexpr (std::is_base_of_v<Eigen::EigenBase<T>, T>)
      return T::ColsAtCompileTime == 1 && T::RowsAtCompileTime == Eigen::Dynamic;
    else
      return false;
  }
  template <typename T>
  static constexpr bool kDynamicEigenVector = IsDynamicEigenVector<T>();
};

ResizeNth Make(int target, size_t n) {
  ResizeNth r{target, n, 0, "", 0};
  return r;
}

template <typename Msg>
int CountSequences() {
  Msg m;
  ResizeNth counter = Make(-1, 0);
  FieldsOf<Msg>::Visit(counter, m);
  return counter.index;
}

template <typename Msg>
Msg WithSequence(int k, size_t n, ResizeNth* info) {
  Msg m;
  ResizeNth resize = Make(k, n);
  FieldsOf<Msg>::Visit(resize, m);
  *info = resize;
  return m;
}

// The entries of the field named `name` after a round trip: the same visitor, counting.
struct SizeOf {
  std::string name;
  size_t size = 0;
  template <typename T, typename Get, typename Has>
  void operator()(const char* key, const T& v, Get&&, Has&&, const FieldRule& rule) {
    Visit(key, v, rule);
  }
  template <typename T>
  void Visit(const char* key, const T& v, const FieldRule& rule) {
    if constexpr (IsOptional<T>::value) {
      if (v) Visit(key, *v, rule);
    } else if constexpr (IsStdVector<T>::value || ResizeNth::kDynamicEigenVector<T>) {
      if (name == key) size = static_cast<size_t>(v.size());
    } else if constexpr (kHasFields<T>) {
      if (rule.json_flat || rule.idl_flat) FieldsOf<T>::Visit(*this, v);
    }
  }
};

// Message -> IDL -> CDR (Fast DDS's PubSubType) -> IDL -> message.
template <typename Msg, typename PubSub>
Msg ThroughTheWire(const Msg& m) {
  auto idl = detail::ToIdl(m);
  PubSub type;
  const uint32_t size = type.getSerializedSizeProvider(&idl)();
  eprosima::fastrtps::rtps::SerializedPayload_t payload(size);
  EXPECT_TRUE(type.serialize(&idl, &payload));
  decltype(idl) back;
  EXPECT_TRUE(type.deserialize(&payload, &back));
  return detail::FromIdl(back);
}

// Messages whose JSON and IDL are still hand-written (no declared fields to walk; the house
// issue's "8 of 32 messages"). Their conversions copy sequences whole (no truncation); the list
// is pinned so that a new undeclared message fails here instead of escaping the walk.
std::vector<std::string>& Undeclared() {
  static std::vector<std::string> names;
  return names;
}

template <typename Msg, typename PubSub>
void CheckEverySequence(const char* query, const char* side) {
  if constexpr (!kHasFields<Msg>) {
    Undeclared().push_back(std::string(query) + " " + side);
    return;
  } else {
  const int count = CountSequences<Msg>();
  for (int k = 0; k < count; ++k) {
    ResizeNth info = Make(0, 0);
    WithSequence<Msg>(k, 0, &info);
    const size_t max = static_cast<size_t>(info.max_size);
    SCOPED_TRACE(std::string(query) + " " + side + "." + info.name + " (maximum " + std::to_string(max) + ")");
    const Msg at_max = WithSequence<Msg>(k, max, &info);
    EXPECT_TRUE(detail::CheckSequenceSizes(at_max).ok()) << detail::CheckSequenceSizes(at_max).message();
    SizeOf after{info.name, 0};
    const Msg back = ThroughTheWire<Msg, PubSub>(at_max);
    FieldsOf<Msg>::Visit(after, back);
    EXPECT_EQ(after.size, max) << "the wire changed the sequence's length";

    const Status past = detail::CheckSequenceSizes(WithSequence<Msg>(k, max + 1, &info));
    ASSERT_FALSE(past.ok());
    EXPECT_NE(past.message().find(info.name), std::string::npos) << past.message();
    EXPECT_NE(past.message().find(std::to_string(max + 1) + " entries"), std::string::npos) << past.message();
  }
  }
}

TEST(MessageLimits, EverySequenceOfEveryQueryHoldsItsMaximumAndRefusesOneMore) {
  int queries = 0;
  ForEachQuery([&](auto q) {
    using Q = decltype(q);
    using Idl = detail::QueryIdl<Q>;
    CheckEverySequence<typename Q::Request, typename Idl::RequestPubSub>(Q::kName, "request");
    CheckEverySequence<typename Q::Reply, typename Idl::ReplyPubSub>(Q::kName, "reply");
    ++queries;
  });
  EXPECT_EQ(queries, static_cast<int>(QueryNames().size()));
  EXPECT_EQ(Undeclared(), (std::vector<std::string>{"stewart_workspace reply",
                                                    "singularity reply", "workspace_map request",
                                                    "workspace_map reply"}));
}

TEST(MessageLimits, ASliceGridHoldsTheDocumentedFourMillionCells) {
  // docs/queries.md: a slice answers up to 4e6 cells (2000 x 2000). The grid's cells used to
  // share the default maximum of 100,000.
  MapQueryReplyMsg reply;
  reply.grid.width = 2000;
  reply.grid.height = 2000;
  reply.grid.data.assign(kMaxSliceCells, 0);
  EXPECT_TRUE(detail::CheckSequenceSizes(reply).ok());
  const auto back = ThroughTheWire<MapQueryReplyMsg, proto::MapQueryReplyPubSubType>(reply);
  EXPECT_EQ(back.grid.data.size(), kMaxSliceCells);
  reply.grid.data.push_back(0);
  EXPECT_EQ(detail::CheckSequenceSizes(reply).message(),
            "grid.data has 4000001 entries, more than its maximum of 4000000");
}

TEST(MessageLimits, NestedSequencesAreCheckedToo) {
  // A path request's crater list is itself bounded, and so is each crater's vertex list.
  PathRequestMsg request;
  request.craters.emplace();
  request.craters->resize(2);
  (*request.craters)[1].assign(200001, geometry::Vec2{0, 0});
  const Status s = detail::CheckSequenceSizes(request);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "craters[1] has 200001 entries, more than its maximum of 200000");
  (*request.craters)[1].resize(200000);
  EXPECT_TRUE(detail::CheckSequenceSizes(request).ok());
}

}  // namespace
}  // namespace cairn::services
