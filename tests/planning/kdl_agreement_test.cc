// Cairn's chains and redundancy resolution against orocos-KDL on the same chains.
#include <gtest/gtest.h>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <kdl/chainiksolvervel_pinv_nso.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <random>

#include "cairn/geometry/arm_presets.h"
#include "cairn/planning/null_space_avoidance.h"
#include "common/kdl_chain.h"

namespace cairn::planning {
namespace {

Eigen::VectorXd RandomQ(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  Eigen::VectorXd q(n);
  for (int i = 0; i < n; ++i) q[i] = u(rng);
  return q;
}

TEST(KdlAgreement, ForwardKinematicsAndJacobianMatch) {
  std::mt19937 rng(21);
  for (const auto& c : {geometry::RoboticsResearch1207(), geometry::StanfordArm(), geometry::Puma600Planar()}) {
    const KDL::Chain kc = testing::ToKdl(c);
    KDL::ChainFkSolverPos_recursive fk(kc);
    KDL::ChainJntToJacSolver jac(kc);
    for (int t = 0; t < 20; ++t) {
      const Eigen::VectorXd q = RandomQ(rng, c.dof());
      KDL::Frame F;
      ASSERT_GE(fk.JntToCart(testing::ToKdl(q), F), 0);
      const Eigen::Isometry3d X = geometry::ForwardKinematics(c, q);
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(F.p(i), X.translation()[i], 1e-12);
        for (int j = 0; j < 3; ++j) EXPECT_NEAR(F.M(i, j), X.linear()(i, j), 1e-12);
      }
      KDL::Jacobian J(c.dof());
      ASSERT_GE(jac.JntToJac(testing::ToKdl(q), J), 0);
      EXPECT_LT((J.data - geometry::Jacobian(c, q, c.dof(), 0)).cwiseAbs().maxCoeff(), 1e-12);
    }
  }
}

// Mode 1 of 1D/1 (no obstacle) is KDL's ChainIkSolverVel_pinv; eq. 3 with KDL's joint-centring
// gradient as z is ChainIkSolverVel_pinv_nso.
TEST(KdlAgreement, JointRatesMatchPinvAndPinvNso) {
  const auto c = geometry::RoboticsResearch1207();
  const KDL::Chain kc = testing::ToKdl(c);
  KDL::ChainIkSolverVel_pinv pinv(kc, 1e-9, 300);
  Eigen::VectorXd opt = Eigen::VectorXd::Zero(7), w = Eigen::VectorXd::Ones(7);
  w[3] = 2.0;
  const double alpha = 0.5;
  KDL::ChainIkSolverVel_pinv_nso nso(kc, testing::ToKdl(opt), testing::ToKdl(w), 1e-9, 300, alpha);
  std::mt19937 rng(22);
  for (int t = 0; t < 20; ++t) {
    const Eigen::VectorXd q = RandomQ(rng, 7);
    Eigen::VectorXd xe(6);
    xe << 0.1, -0.05, 0.02, 0.2, 0.1, -0.3;
    const KDL::Twist v(KDL::Vector(xe[0], xe[1], xe[2]), KDL::Vector(xe[3], xe[4], xe[5]));
    KDL::JntArray qd(7), qd_nso(7);
    ASSERT_GE(pinv.CartToJnt(testing::ToKdl(q), v, qd), 0);
    const auto ours = ComputeNullSpaceStep(c, q, xe, TaskKind::kPose, {}, {});
    EXPECT_LT((ours.qdot - qd.data).norm(), 1e-8 * (1 + qd.data.norm())) << "trial " << t;

    ASSERT_GE(nso.CartToJnt(testing::ToKdl(q), v, qd_nso), 0);
    double g = 0, A = 0;
    for (int i = 0; i < 7; ++i) {
      g += 0.5 * w[i] * (q[i] - opt[i]) * (q[i] - opt[i]);
      A += w[i] * w[i] * (q[i] - opt[i]) * (q[i] - opt[i]);
    }
    const Eigen::VectorXd z = -2 * alpha * g * (w.array() * (q - opt).array()).matrix() / A;
    const Eigen::VectorXd eq3 = RedundancyResolution(geometry::Jacobian(c, q, 7, 0), xe, z);
    EXPECT_LT((eq3 - qd_nso.data).norm(), 1e-8 * (1 + qd_nso.data.norm())) << "trial " << t;
  }
}

}  // namespace
}  // namespace cairn::planning
