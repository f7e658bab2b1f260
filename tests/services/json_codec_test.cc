#include "common/status_testing.h"
#include "cairn/services/json_codec.h"
#include "cairn/services/map_messages.h"
#include "detail/json_custom.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace cairn::services {
namespace {

TEST(JsonCodecTest, ParsesTheContractFields) {
  PathRequestMsg r;
  std::string error;
  ASSERT_TRUE(cairn::testing::IsOk(ParsePathRequest(
      R"({"type":"path","id":"a1","start":[0,0],"goal":[30.48,30.48],"robot_radius":2.5,
          "craters":[[[1,1],[2,1],[2,2]]]})",
      &r)))
      << error;
  EXPECT_EQ(r.id, "a1");
  EXPECT_DOUBLE_EQ(r.query.goal.y, 30.48);
  EXPECT_DOUBLE_EQ(r.query.robot_radius, 2.5);
  EXPECT_DOUBLE_EQ(r.query.chord_tolerance, 0.02);
  ASSERT_TRUE(r.craters.has_value());
  EXPECT_EQ(r.craters->at(0).size(), 3u);
}

TEST(JsonCodecTest, OmittedCratersMeanTheWorldSet) {
  PathRequestMsg r;
  ASSERT_TRUE(ParsePathRequest(R"({"type":"path","id":"x","start":[0,0],"goal":[1,1],
                                   "robot_radius":1})", &r).ok());
  EXPECT_FALSE(r.craters.has_value());
}

TEST(JsonCodecTest, NonFiniteStringsAreNumbers) {
  PathRequestMsg r;
  ASSERT_TRUE(ParsePathRequest(R"({"id":"n","start":["NaN",0],"goal":[1,"-Infinity"],
                                   "robot_radius":1})", &r).ok());
  EXPECT_TRUE(std::isnan(r.query.start.x));
  EXPECT_TRUE(std::isinf(r.query.goal.y));
}

TEST(JsonCodecTest, MalformedInputGivesMessagesAndKeepsTheId) {
  PathRequestMsg r;
  std::string error;
  error = ParsePathRequest("{not json", &r).message();
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("malformed JSON"), std::string::npos);
  error = ParsePathRequest(R"({"id":"k","start":[0],"goal":[1,1],"robot_radius":1})", &r).message();
  EXPECT_FALSE(error.empty());
  EXPECT_EQ(r.id, "k");
  EXPECT_NE(error.find("start"), std::string::npos);
  error = ParsePathRequest(R"({"id":"k","start":[0,0],"goal":[1,1]})", &r).message();
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("robot_radius"), std::string::npos);
  error = ParsePathRequest(R"({"id":"k","start":[0,0],"goal":[1,1],"robot_radius":1,
                                    "craters":[[[0,0],[1,"x"]]]})", &r).message();
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("crater 0 vertex 1"), std::string::npos) << error;
}

TEST(JsonCodecTest, ReplyRoundTrips) {
  PathReplyMsg reply;
  reply.id = "r";
  reply.status = QueryStatus::kNoPath;
  reply.message = "m";
  reply.path = {{0.1, 0.2}, {1.0 / 3.0, 2}};
  reply.length = 1.0 / 7.0;
  PathReplyMsg back;
  {
    const auto st = ParsePathReply(PathReplyToJson(reply), &back);
    ASSERT_TRUE(st.ok()) << st.message();
  }
  EXPECT_EQ(back.id, "r");
  EXPECT_EQ(back.status, QueryStatus::kNoPath);
  EXPECT_EQ(back.path[1].x, 1.0 / 3.0);  // full precision survives
  EXPECT_EQ(back.length, 1.0 / 7.0);
}


// Issue "Hostile input": each of these once crashed `cairn query` (uncaught nlohmann exceptions at
// parse or when the error reply was printed, or the recursive parser's stack).
TEST(JsonCodecTest, HostileDocumentsGetCleanErrors) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  const std::vector<std::string> hostile = {
      "{\"type\":\"path\",\"id\":\"\xff\",\"start\":[0,0],\"goal\":[1,1],\"robot_radius\":1}",
      "{\"type\":\"path\",\"id\":\"a\xC3\",\"start\":[0,0]}",
      R"({"type":"path","id":"big","start":[1e999,0],"goal":[1,1],"robot_radius":1})",
      R"({"type":"path","id":"small","start":[-1e999,0],"goal":[1,1],"robot_radius":1})",
      R"({"type":"path","id":"deep","start":)" + deep + "}",
      deep,
  };
  for (const auto& text : hostile) {
    PathRequestMsg r;
    std::string error;
    error = ParsePathRequest(text, &r).message();
    EXPECT_FALSE(error.empty());
    EXPECT_FALSE(error.empty());
    PathReplyMsg reply;
    reply.id = r.id;
    reply.message = error;
    std::string printed;
    ASSERT_NO_THROW(printed = PathReplyToJson(reply));
    EXPECT_TRUE(nlohmann::json::accept(printed)) << printed;  // valid UTF-8 JSON
  }
  std::string error;
  PathRequestMsg r;
  error = ParsePathRequest(R"({"type":"path","id":"big","start":[1e999,0]})", &r).message();
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("out of range"), std::string::npos) << error;
  EXPECT_EQ(r.id, "");  // the document never parsed, so no id could be recovered
}

TEST(JsonCodecTest, MisspelledFieldsAreErrorsNamingTheNearestField) {
  PathRequestMsg r;
  std::string error;
  error = ParsePathRequest(
      R"({"type":"path","id":"typo","start":[0,0],"goal":[1,1],"robot_radius":1,"chord_tolerence":0.1})", &r).message();
  EXPECT_FALSE(error.empty());
  EXPECT_EQ(error, "unknown field chord_tolerence; did you mean chord_tolerance?");
  EXPECT_EQ(r.id, "typo");
  error = ParsePathRequest(
      R"({"type":"path","start":[0,0],"goal":[1,1],"robot_radius":1,"moving_obstacles":[{"position":[0,0,0],"radius":1,"velocty":[1,0,0]}]})",
      &r).message();
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("moving_obstacles[0].velocty; did you mean velocity?"), std::string::npos) << error;
}

TEST(JsonCodecTest, DeadlineIsWholeMillisecondsWithinAnHour) {
  PathRequestMsg r;
  std::string error;
  const std::string head = R"({"type":"path","start":[0,0],"goal":[1,1],"robot_radius":1,"deadline_ms":)";
  {
    const auto st = ParsePathRequest(head + "250}", &r);
    ASSERT_TRUE(st.ok()) << st.message();
  }
  EXPECT_EQ(r.deadline_ms, 250);
  PathRequestMsg back;
  {
    const auto st = ParsePathRequest(PathRequestToJson(r), &back);
    ASSERT_TRUE(st.ok()) << st.message();
  }
  EXPECT_EQ(back.deadline_ms, 250);
  for (const char* bad : {"0", "-5", "1.5", "3600001", "\"10\"", "1e300"}) {
    error = ParsePathRequest(head + bad + "}", &r).message();
  EXPECT_FALSE(error.empty()) << bad;
    EXPECT_NE(error.find("deadline_ms must be a whole number"), std::string::npos) << bad << ": " << error;
  }
}

}  // namespace
}  // namespace cairn::services

namespace cairn::services {
namespace {

// The `map` reply's stream is base64 in JSON: RFC 4648's own test vectors (section 10), both ways,
// then every length 0..300 of seeded bytes back to themselves, and the malformed refused.
TEST(JsonCodec, MapBytesAreBase64AsRfc4648Writes) {
  const std::vector<std::pair<std::string, std::string>> vectors = {
      {"", ""}, {"f", "Zg=="}, {"fo", "Zm8="}, {"foo", "Zm9v"}, {"foob", "Zm9vYg=="}, {"fooba", "Zm9vYmE="},
      {"foobar", "Zm9vYmFy"}};
  for (const auto& [plain, coded] : vectors) {
    MapReplyMsg reply;
    reply.status = QueryStatus::kOk;
    reply.data.bytes = plain;
    EXPECT_EQ(nlohmann::json::parse(MapReplyToJson(reply))["data"], coded) << plain;
    ByteString back;
    detail::JsonCustom<ByteString>::Read(coded, back, "data");
    EXPECT_EQ(back.bytes, plain) << coded;
  }
  std::mt19937 rng(7);
  for (size_t n = 0; n <= 300; ++n) {
    ByteString b;
    for (size_t i = 0; i < n; ++i) b.bytes.push_back(static_cast<char>(rng() & 0xff));
    ByteString back;
    detail::JsonCustom<ByteString>::Read(detail::JsonCustom<ByteString>::Write(b), back, "data");
    EXPECT_EQ(back.bytes, b.bytes) << n << " bytes";
  }
  for (const char* bad : {"Zg=", "Zm9", "Zg=a", "Z===", "Zm9v!A==", "Zm 9", "=Zm9"}) {
    ByteString back;
    EXPECT_THROW(detail::JsonCustom<ByteString>::Read(bad, back, "data"), detail::JsonError) << bad;
  }
  ByteString back;
  EXPECT_THROW(detail::JsonCustom<ByteString>::Read(42, back, "data"), detail::JsonError);
}

}  // namespace
}  // namespace cairn::services
