#include "cairn/planning/arm_interception.h"

#include <gtest/gtest.h>

#include <random>

#include "cairn/geometry/arm_presets.h"
#include "cairn/geometry/inverse_kinematics.h"

namespace cairn::planning {
namespace {

// IK o FK = identity on seeded configurations within the limits.
TEST(InverseKinematics, RecoversPosesFromForwardKinematics) {
  std::mt19937 rng(560);
  for (const auto& c : {geometry::Puma560(), geometry::RoboticsResearch1207()}) {
    int converged = 0;
    for (int t = 0; t < 50; ++t) {
      Eigen::VectorXd q(c.dof());
      for (int i = 0; i < c.dof(); ++i)
        q[i] = std::uniform_real_distribution<double>(0.8 * c.limits[i].first, 0.8 * c.limits[i].second)(rng);
      const Eigen::Isometry3d X = geometry::ForwardKinematics(c, q);
      Eigen::VectorXd seed = q;
      for (int i = 0; i < c.dof(); ++i) seed[i] += std::uniform_real_distribution<double>(-0.2, 0.2)(rng);
      const auto r = geometry::SolveIk(c, X, seed);
      if (!r.converged) continue;
      ++converged;
      const Eigen::Isometry3d Y = geometry::ForwardKinematics(c, r.q);
      EXPECT_LT((Y.translation() - X.translation()).norm(), 1e-6);
      EXPECT_LT((Y.linear() - X.linear()).norm(), 1e-5);
    }
    EXPECT_GE(converged, 45) << c.dof() << " joints";
  }
}

Eigen::Isometry3d Pose(const Eigen::Vector3d& p, double yaw) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = p;
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return X;
}

ArmInterceptProblem Puma() {
  ArmInterceptProblem p;
  p.chain = geometry::Puma560();
  p.q_now = Eigen::VectorXd::Zero(6);
  p.q_now << 0, -0.6, 1.8, 0, 0.5, 0;
  p.X_WS.translation() = Eigen::Vector3d(0, 0, 0.67);  // shoulder above the table
  p.X_MT.translation() = Eigen::Vector3d(0, 0, 0.1);   // gripper 10 cm past the flange
  // Grasp from above: tool z down, jaws across the tangent, 3 cm above the object frame.
  p.X_OG.translation() = Eigen::Vector3d(0, 0, 0.03);
  p.X_OG.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  p.max_joint_speed = 1.0;
  p.horizon = 8;
  return p;
}

// A train moving along y at 0.15 m/s past the arm (Allen et al.'s 10-20 cm/s).
TEST(ArmInterception, Figure11TransformEquationHoldsAtTheEarliestFeasibleTime) {
  const auto p = Puma();
  auto object = [](double t) { return Pose(Eigen::Vector3d(0.55, -0.5 + 0.15 * t, 0.0), M_PI / 2); };
  const auto r = EarliestArmInterception(object, p);
  ASSERT_TRUE(r.found) << r.reason;
  // Base * T6 * Tool = Obj * Grasp (Drive = I at contact).
  const Eigen::Isometry3d lhs = p.X_WS * geometry::ForwardKinematics(p.chain, r.q) * p.X_MT;
  const Eigen::Isometry3d rhs = object(r.time) * p.X_OG;
  EXPECT_LT((lhs.translation() - rhs.translation()).norm(), 1e-5);
  EXPECT_LT((lhs.linear() - rhs.linear()).norm(), 1e-4);
  EXPECT_LE(r.joint_time, r.time + 1e-12);
  EXPECT_GE(r.sigma_min, p.min_sigma);
  EXPECT_NEAR(r.gripper_yaw, M_PI / 2, 1e-12);  // aligned with the tangent
  for (int i = 0; i < 6; ++i) {
    EXPECT_GE(r.q[i], p.chain.limits[i].first);
    EXPECT_LE(r.q[i], p.chain.limits[i].second);
  }
  // Earliest: no feasible meeting before it.
  auto shorter = p;
  shorter.horizon = r.time - p.dt;
  if (shorter.horizon >= 0) {
    EXPECT_FALSE(EarliestArmInterception(object, shorter).found);
  }
  // A faster arm meets it no later.
  auto fast = p;
  fast.max_joint_speed = 4.0;
  const auto rf = EarliestArmInterception(object, fast);
  ASSERT_TRUE(rf.found);
  EXPECT_LE(rf.time, r.time);
}

TEST(ArmInterception, OutOfReachIsReportedWithTheReason) {
  const auto p = Puma();
  const auto r = EarliestArmInterception([](double t) { return Pose(Eigen::Vector3d(3.0, t, 0), 0); }, p);
  EXPECT_FALSE(r.found);
  EXPECT_NE(r.reason.find("out of reach"), std::string::npos) << r.reason;
}

}  // namespace
}  // namespace cairn::planning
