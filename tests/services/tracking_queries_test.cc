#include <gtest/gtest.h>

#include <cmath>

#include "common/files.h"
#include "common/status_testing.h"
#include "cairn/services/handlers.h"
#include "cairn/services/tracking_queries.h"
#include "cairn/services/tracking_messages.h"

namespace cairn::services {
namespace {

TEST(TrackingQueriesTest, ArcLengthEstimateContract) {
  ArcLengthRequestMsg r;
  ASSERT_TRUE(cairn::testing::IsOk(ParseArcLengthRequest(R"({"type":"arc_length_estimate","id":"a","s1":1.0844806,
                                       "s2":1.1489125})", &r)));
  const ArcLengthReplyMsg reply = HandleArcLength(r);
  ASSERT_EQ(reply.status, QueryStatus::kOk);
  EXPECT_NEAR(reply.s0, 1.0, 1e-5);
  EXPECT_NEAR(reply.sigma, 0.4, 1e-5);
  EXPECT_NE(ArcLengthReplyToJson(reply).find("\"s0\""), std::string::npos);
  r.s2 = 0.5;  // below s1: impossible moments
  EXPECT_EQ(Answer<ArcLengthQuery>(r, QueryContext{}).status, QueryStatus::kInvalidRequest);
  r.s1 = std::nan("");
  EXPECT_EQ(Answer<ArcLengthQuery>(r, QueryContext{}).status, QueryStatus::kInvalidRequest);
}

TEST(TrackingQueriesTest, PredictAndInterceptContracts) {
  PredictRequestMsg p;
  std::string error;
  ASSERT_TRUE(cairn::testing::IsOk(ParsePredictRequest(
      R"({"id":"p","samples":[[0,0,0,0],[0.1,0.01,0,0],[0.2,0.02,0,0],[0.3,0.03,0,0]],
          "horizon":1.0})", &p)));
  const PredictReplyMsg pr = HandlePredict(p);
  ASSERT_EQ(pr.status, QueryStatus::kOk) << pr.message;
  EXPECT_NEAR(pr.prediction.position.x(), 0.13, 1e-9);  // straight line at 0.1 m/s
  EXPECT_NEAR(pr.prediction.curvature, 0.0, 1e-9);
  PredictRequestMsg malformed;
  error = ParsePredictRequest(R"({"id":"q","samples":[[0,0,0]],"horizon":1})", &malformed).message();
  EXPECT_FALSE(error.empty());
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
  EXPECT_EQ(Answer<InterceptQuery>(i, QueryContext{}).status, QueryStatus::kInvalidRequest);
}

}  // namespace
}  // namespace cairn::services

#include <fstream>
#include <sstream>

#include "cairn/geometry/arm_presets.h"
#include "cairn/geometry/stewart.h"

namespace cairn::services {
namespace {

// The PUMA 560 meets the predicted train: Base * T6 * Tool puts the grasp frame on the object at
// the reported point, jaws along the tangent (Allen et al. Figure 11 and section 6).
TEST(TrackingQueriesTest, ArmInterceptionSolvesTheFigure11TransformEquation) {
  InterceptRequestMsg r;
  {
    const auto st = ParseInterceptRequest(cairn::testing::DocsExample("predict_intercept_arm.json"), &r);
    ASSERT_TRUE(st.ok()) << st.message();
  }
  ASSERT_TRUE(r.arm.has_value());
  const auto reply = HandleIntercept(r);
  ASSERT_EQ(reply.status, QueryStatus::kOk) << reply.message;
  EXPECT_TRUE(reply.arm);
  const auto& a = *r.arm;
  const auto chain = geometry::Puma560();
  const Eigen::Isometry3d X_WT = geometry::PoseFromRpy(a.base.position, a.base.rpy) *
                                 geometry::ForwardKinematics(chain, reply.joint_solution) *
                                 geometry::PoseFromRpy(a.tool.position, a.tool.rpy);
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() = reply.point;
  X_WO.linear() = Eigen::AngleAxisd(reply.gripper_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Isometry3d X_WG = X_WO * geometry::PoseFromRpy(a.grasp.position, a.grasp.rpy);
  EXPECT_LT((X_WT.translation() - X_WG.translation()).norm(), 1e-5);
  EXPECT_LT((X_WT.linear() - X_WG.linear()).norm(), 1e-4);
  EXPECT_LE(reply.joint_time, reply.time);
  EXPECT_GT(reply.sigma_min, 1e-3);
  // The train moves along +y at the meeting point (heading near 90 degrees on this arc).
  EXPECT_NEAR(reply.gripper_yaw, M_PI / 2, 0.3);
  // The point robot variant of the same request is still answered.
  InterceptRequestMsg point = r;
  point.arm.reset();
  point.robot = Eigen::Vector3d(0.4, 0, 0);
  point.max_speed = 0.5;
  EXPECT_EQ(HandleIntercept(point).status, QueryStatus::kOk);
}

TEST(TrackingQueriesTest, ArmInterceptionRejectsBadArms) {
  InterceptRequestMsg r;
  {
    const auto st = ParseInterceptRequest(cairn::testing::DocsExample("predict_intercept_arm.json"), &r);
    ASSERT_TRUE(st.ok()) << st.message();
  }
  auto bad = r;
  bad.arm->q = Eigen::VectorXd::Zero(5);
  EXPECT_EQ(HandleIntercept(bad).status, QueryStatus::kInvalidRequest);
  bad = r;
  bad.arm->chain.preset = "robbie";
  EXPECT_EQ(HandleIntercept(bad).status, QueryStatus::kInvalidRequest);
  bad = r;
  bad.arm->max_joint_speed = 0;
  EXPECT_EQ(HandleIntercept(bad).status, QueryStatus::kInvalidRequest);
  bad = r;
  bad.arm->base.position = Eigen::Vector3d(10, 0, 0);  // far from the train
  const auto far = HandleIntercept(bad);
  EXPECT_EQ(far.status, QueryStatus::kNoSolution);
  EXPECT_NE(far.message.find("out of reach"), std::string::npos) << far.message;
}

}  // namespace
}  // namespace cairn::services
