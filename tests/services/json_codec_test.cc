#include "cairn/services/json_codec.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cairn::services {
namespace {

TEST(JsonCodecTest, ParsesTheContractFields) {
  PathRequestMsg r;
  std::string error;
  ASSERT_TRUE(ParsePathRequest(
      R"({"type":"path","id":"a1","start":[0,0],"goal":[30.48,30.48],"robot_radius":2.5,
          "craters":[[[1,1],[2,1],[2,2]]]})",
      &r, &error))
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
  std::string error;
  ASSERT_TRUE(ParsePathRequest(R"({"type":"path","id":"x","start":[0,0],"goal":[1,1],
                                   "robot_radius":1})", &r, &error));
  EXPECT_FALSE(r.craters.has_value());
}

TEST(JsonCodecTest, NonFiniteStringsAreNumbers) {
  PathRequestMsg r;
  std::string error;
  ASSERT_TRUE(ParsePathRequest(R"({"id":"n","start":["NaN",0],"goal":[1,"-Infinity"],
                                   "robot_radius":1})", &r, &error));
  EXPECT_TRUE(std::isnan(r.query.start.x));
  EXPECT_TRUE(std::isinf(r.query.goal.y));
}

TEST(JsonCodecTest, MalformedInputGivesMessagesAndKeepsTheId) {
  PathRequestMsg r;
  std::string error;
  EXPECT_FALSE(ParsePathRequest("{not json", &r, &error));
  EXPECT_NE(error.find("malformed JSON"), std::string::npos);
  EXPECT_FALSE(ParsePathRequest(R"({"id":"k","start":[0],"goal":[1,1],"robot_radius":1})", &r,
                                &error));
  EXPECT_EQ(r.id, "k");
  EXPECT_NE(error.find("start"), std::string::npos);
  EXPECT_FALSE(ParsePathRequest(R"({"id":"k","start":[0,0],"goal":[1,1]})", &r, &error));
  EXPECT_NE(error.find("robot_radius"), std::string::npos);
  EXPECT_FALSE(ParsePathRequest(R"({"id":"k","start":[0,0],"goal":[1,1],"robot_radius":1,
                                    "craters":[[[0,0],[1,"x"]]]})", &r, &error));
  EXPECT_NE(error.find("crater 0 vertex 1"), std::string::npos) << error;
}

TEST(JsonCodecTest, ReplyRoundTrips) {
  PathReplyMsg reply;
  reply.id = "r";
  reply.status = planning::PathStatus::kNoPath;
  reply.message = "m";
  reply.path = {{0.1, 0.2}, {1.0 / 3.0, 2}};
  reply.length = 1.0 / 7.0;
  PathReplyMsg back;
  std::string error;
  ASSERT_TRUE(ParsePathReply(PathReplyToJson(reply), &back, &error)) << error;
  EXPECT_EQ(back.id, "r");
  EXPECT_EQ(back.status, planning::PathStatus::kNoPath);
  EXPECT_EQ(back.path[1].x, 1.0 / 3.0);  // full precision survives
  EXPECT_EQ(back.length, 1.0 / 7.0);
}

}  // namespace
}  // namespace cairn::services
