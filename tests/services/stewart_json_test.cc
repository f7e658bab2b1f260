#include <gtest/gtest.h>

#include <cmath>

#include "common/status_testing.h"
#include "cairn/services/handlers.h"
#include "cairn/services/stewart_queries.h"
#include "cairn/services/stewart_messages.h"

namespace cairn::services {
namespace {

TEST(StewartJsonTest, ParsesPresetPoseAndTrajectory) {
  StewartCheckRequestMsg r;
  ASSERT_TRUE(cairn::testing::IsOk(ParseStewartCheckRequest(
      R"({"type":"stewart_check","id":"a","platform":"space_emulator",
          "pose":{"position":[0,0,1.78],"rpy":[0.1,0,0]}})", &r)));
  EXPECT_EQ(r.id, "a");
  EXPECT_EQ(r.platform.preset, "space_emulator");
  ASSERT_TRUE(r.pose);
  EXPECT_DOUBLE_EQ(r.pose->rpy.x(), 0.1);
  ASSERT_TRUE(cairn::testing::IsOk(ParseStewartCheckRequest(
      R"({"id":"t","platform":"calibration_study","trajectory":{"from":{"position":[0,0,1.7]},
          "to":{"position":[0,0,1.8]},"duration":2}})", &r)));
  ASSERT_TRUE(r.trajectory);
  EXPECT_DOUBLE_EQ(r.trajectory->accel_time, 0.5);
  EXPECT_DOUBLE_EQ(r.trajectory->period, 0.05);
}

TEST(StewartJsonTest, ExplicitPlatformAndErrors) {
  StewartFkRequestMsg r;
  std::string error;
  ASSERT_TRUE(cairn::testing::IsOk(ParseStewartFkRequest(
      R"({"id":"e","platform":{"base":[[1,0,0],[0,1,0],[-1,0,0],[0,-1,0],[0.7,0.7,0],[-0.7,-0.7,0]],
          "plate":[[0.3,0,0],[0,0.3,0],[-0.3,0,0],[0,-0.3,0],[0.2,0.2,0],[-0.2,-0.2,0]],
          "leg_min":0.5,"leg_max":2},"leg_lengths":[1,1,1,1,1,1],"all":true})", &r)));
  EXPECT_TRUE(r.all);
  EXPECT_EQ(r.platform.platform.p_BBi[1].y(), 1.0);
  error = ParseStewartFkRequest(R"({"id":"x","platform":"nope","leg_lengths":[1]})", &r).message();
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("unknown platform preset"), std::string::npos);
  EXPECT_EQ(r.id, "x");
  error = ParseStewartFkRequest(R"({"id":"x","platform":{"base":[[0,0,0]],"plate":[[0,0,0]]},"leg_lengths":[]})",
                                     &r).message();
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("6 points"), std::string::npos) << error;
}

TEST(StewartJsonTest, HandlerStatuses) {
  StewartFkRequestMsg r;
  ASSERT_TRUE(cairn::testing::IsOk(ParseStewartFkRequest(
      R"({"id":"n","platform":"space_emulator","leg_lengths":[1,1,1,1,1,"NaN"]})", &r)));
  StewartFkReplyMsg reply = Answer<StewartFkQuery>(r, QueryContext{});
  EXPECT_EQ(reply.status, QueryStatus::kInvalidRequest);
  EXPECT_NE(reply.message.find("leg_lengths[5]"), std::string::npos) << reply.message;
  EXPECT_NE(StewartFkReplyToJson(reply).find("\"INVALID_REQUEST\""), std::string::npos);
  StewartCheckRequestMsg both;
  both.platform = {"space_emulator", geometry::SpaceEmulatorPlatform()};
  EXPECT_EQ(Answer<StewartCheckQuery>(both, QueryContext{}).status, QueryStatus::kInvalidRequest);  // neither given
}

}  // namespace
}  // namespace cairn::services
