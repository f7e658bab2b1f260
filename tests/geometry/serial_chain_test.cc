#include "cairn/geometry/serial_chain.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace cairn::geometry {
namespace {

constexpr double kPi = M_PI;
constexpr double k90 = kPi / 2;

SerialChain RandomChain(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  SerialChain c;
  for (int i = 0; i < n; ++i)
    c.joints.push_back({rng() % 3 == 0 ? JointType::kPrismatic : JointType::kRevolute, u(rng), u(rng),
                        u(rng), u(rng)});
  return c;
}

Eigen::VectorXd RandomQ(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(-kPi, kPi);
  Eigen::VectorXd q(n);
  for (int i = 0; i < n; ++i) q[i] = u(rng);
  return q;
}

TEST(SerialChain, AnalyticJacobianMatchesNumericAtEveryPointAndFrame) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 1 + trial % 7;
    const SerialChain c = RandomChain(rng, n);
    const Eigen::VectorXd q = RandomQ(rng, n);
    for (int k = 0; k <= n; ++k)
      for (int e : {0, k, n}) {
        const Eigen::MatrixXd Ja = Jacobian(c, q, k, e), Jn = NumericJacobian(c, q, k, e);
        ASSERT_LT((Ja - Jn).cwiseAbs().maxCoeff(), 1e-7) << "trial " << trial << " point " << k << " frame " << e
                                                        << "\n" << Ja << "\n\n" << Jn;
      }
  }
}

TEST(SerialChain, PointJacobianMatchesFiniteDifferences) {
  std::mt19937 rng(11);
  const SerialChain c = RandomChain(rng, 5);
  const Eigen::VectorXd q = RandomQ(rng, 5);
  const auto X = FramePoses(c, q);
  for (int link = 1; link <= 5; ++link) {
    const Eigen::Vector3d p_L(0.1, -0.2, 0.3);  // fixed in link frame
    const Eigen::MatrixXd J = PointJacobian(c, X, link, X[link] * p_L);
    for (int i = 0; i < 5; ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp[i] += 1e-6;
      qm[i] -= 1e-6;
      const Eigen::Vector3d v = (FramePoses(c, qp)[link] * p_L - FramePoses(c, qm)[link] * p_L) / 2e-6;
      EXPECT_LT((J.col(i) - v).norm(), 1e-7) << "link " << link << " joint " << i;
    }
  }
}

// Doty 2B/1 Example 1 (Table 1, RPRR): the midframe Jacobian of eq. 2-3.
TEST(SerialChain, Doty2B1Example1MidframeJacobian) {
  SerialChain c;
  c.joints = {{JointType::kRevolute, 0, 0, 0, k90},
              {JointType::kPrismatic, 0, k90, 0, k90},
              {JointType::kRevolute, 0, 0, 0, k90},
              {JointType::kRevolute, 0, 0, 0, 0}};
  std::mt19937 rng(3);
  for (int t = 0; t < 10; ++t) {
    Eigen::VectorXd q = RandomQ(rng, 4);
    q[1] = 0.2 + 0.1 * t;  // d2
    const double d2 = q[1], s3 = std::sin(q[2]), c3 = std::cos(q[2]);
    Eigen::MatrixXd paper(6, 4);
    paper << 0, 0, 0, 0,  //
        0, 1, 0, 0,       //
        d2, 0, 0, 0,      //
        1, 0, 0, s3,      //
        0, 0, 0, -c3,     //
        0, 0, 1, 0;
    EXPECT_LT((Jacobian(c, q, 2, 2) - paper).cwiseAbs().maxCoeff(), 1e-12) << Jacobian(c, q, 2, 2);
  }
}

// Doty 2B/1 Examples 2 and 3 (Table 2, RRRP): eq. 2-7 at frame 2 and eq. 2-11 at frame 3.
TEST(SerialChain, Doty2B1Examples2And3Jacobians) {
  const double a2 = 0.7, a3 = 0.4;
  SerialChain c;
  c.joints = {{JointType::kRevolute, 0, 0, 0, k90},
              {JointType::kRevolute, 0, 0, a2, k90},
              {JointType::kRevolute, 0, 0, a3, k90},
              {JointType::kPrismatic, 0.3, 0, 0, 0}};
  std::mt19937 rng(5);
  for (int t = 0; t < 10; ++t) {
    const Eigen::VectorXd q = RandomQ(rng, 4);
    const double s2 = std::sin(q[1]), c2 = std::cos(q[1]), s3 = std::sin(q[2]), c3 = std::cos(q[2]);
    Eigen::MatrixXd J2(6, 4), J3(6, 4);
    J2 << 0, 0, 0, s3,   //
        -a2 * c2, 0, 0, -c3,  //
        0, -a2, 0, 0,    //
        s2, 0, 0, 0,     //
        0, 1, 0, 0,      //
        -c2, 0, 1, 0;
    J3 << -a2 * c2 * s3, 0, 0, 0,                  //
        a3 * s2 * s3, -a2 - a3 * c3, 0, 0,         //
        a3 * c2 + a2 * c2 * c3, 0, -a3, 1,         //
        c3 * s2, s3, 0, 0,                         //
        -c2, 0, 1, 0,                              //
        s2 * s3, -c3, 0, 0;
    EXPECT_LT((Jacobian(c, q, 2, 2) - J2).cwiseAbs().maxCoeff(), 1e-12) << "\n" << Jacobian(c, q, 2, 2);
    EXPECT_LT((Jacobian(c, q, 3, 3) - J3).cwiseAbs().maxCoeff(), 1e-12) << "\n" << Jacobian(c, q, 3, 3);
  }
}

TEST(SerialChain, ValidationNamesTheProblem) {
  SerialChain c;
  EXPECT_FALSE(ValidateChain(c).ok());
  c.joints = {{JointType::kRevolute, 0, NAN, 0, 0}};
  ASSERT_FALSE(ValidateChain(c).ok());
  EXPECT_NE(ValidateChain(c).message().find("non-finite"), std::string::npos);
  c.joints[0].theta = 0;
  EXPECT_TRUE(ValidateChain(c).ok());
  c.limits = {{1, 0}};
  EXPECT_FALSE(ValidateChain(c).ok());
  c.limits.clear();
  EXPECT_FALSE(ValidateJointVector(c, Eigen::VectorXd::Zero(2)).ok());
  EXPECT_FALSE(ValidateJointVector(c, Eigen::VectorXd::Constant(1, INFINITY)).ok());
  EXPECT_TRUE(ValidateJointVector(c, Eigen::VectorXd::Zero(1)).ok());
}

}  // namespace
}  // namespace cairn::geometry
