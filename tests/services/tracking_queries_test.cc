#include <gtest/gtest.h>

#include <cmath>

#include "cairn/services/tracking_messages.h"

namespace cairn::services {
namespace {

TEST(TrackingQueriesTest, ArcLengthEstimateContract) {
  ArcLengthRequestMsg r;
  std::string error;
  ASSERT_TRUE(ParseArcLengthRequest(R"({"type":"arc_length_estimate","id":"a","s1":1.0844806,
                                       "s2":1.1489125})", &r, &error)) << error;
  const ArcLengthReplyMsg reply = HandleArcLength(r);
  ASSERT_EQ(reply.status, QueryStatus::kOk);
  EXPECT_NEAR(reply.s0, 1.0, 1e-5);
  EXPECT_NEAR(reply.sigma, 0.4, 1e-5);
  EXPECT_NE(ArcLengthReplyToJson(reply).find("\"s0\""), std::string::npos);
  r.s2 = 0.5;  // below s1: impossible moments
  EXPECT_EQ(HandleArcLength(r).status, QueryStatus::kInvalidRequest);
  r.s1 = std::nan("");
  EXPECT_EQ(HandleArcLength(r).status, QueryStatus::kInvalidRequest);
}

TEST(TrackingQueriesTest, PredictAndInterceptContracts) {
  PredictRequestMsg p;
  std::string error;
  ASSERT_TRUE(ParsePredictRequest(
      R"({"id":"p","samples":[[0,0,0,0],[0.1,0.01,0,0],[0.2,0.02,0,0],[0.3,0.03,0,0]],
          "horizon":1.0})", &p, &error)) << error;
  const PredictReplyMsg pr = HandlePredict(p);
  ASSERT_EQ(pr.status, QueryStatus::kOk) << pr.message;
  EXPECT_NEAR(pr.prediction.position.x(), 0.13, 1e-9);  // straight line at 0.1 m/s
  EXPECT_NEAR(pr.prediction.curvature, 0.0, 1e-9);
  PredictRequestMsg malformed;
  EXPECT_FALSE(ParsePredictRequest(R"({"id":"q","samples":[[0,0,0]],"horizon":1})", &malformed,
                                   &error));
  EXPECT_NE(error.find("[t, x, y, z]"), std::string::npos);
  PredictRequestMsg backwards = p;
  std::swap(backwards.samples[0].t, backwards.samples[1].t);
  EXPECT_EQ(HandlePredict(backwards).status, QueryStatus::kInvalidRequest);

  InterceptRequestMsg i;
  i.samples = p.samples;
  i.robot = {1.0, 0.0, 0.0};
  i.max_speed = 0.2;
  const InterceptReplyMsg ir = HandleIntercept(i);
  ASSERT_EQ(ir.status, QueryStatus::kOk) << ir.message;
  // Object at x = 0.03 + 0.1 t, robot at 1 closing at 0.2: meet when 0.97 - 0.1 t = 0.2 t.
  EXPECT_NEAR(ir.time, 0.97 / 0.3, 1e-4);
  EXPECT_LE(ir.robot_speed, 0.2 + 1e-6);
  i.max_speed = 0.01;
  i.robot = {-1, 0, 0};  // behind a faster object
  EXPECT_EQ(HandleIntercept(i).status, QueryStatus::kNoSolution);
  i.max_speed = -1;
  EXPECT_EQ(HandleIntercept(i).status, QueryStatus::kInvalidRequest);
}

}  // namespace
}  // namespace cairn::services
