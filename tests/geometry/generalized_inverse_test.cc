#include "cairn/geometry/generalized_inverse.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

namespace cairn::geometry {
namespace {

Eigen::MatrixXd RandomMatrix(std::mt19937& rng, int m, int n, int rank) {
  std::normal_distribution<double> g;
  Eigen::MatrixXd A(m, rank), B(rank, n);
  for (int i = 0; i < A.size(); ++i) A.data()[i] = g(rng);
  for (int i = 0; i < B.size(); ++i) B.data()[i] = g(rng);
  return A * B;
}

Eigen::MatrixXd RandomMetric(std::mt19937& rng, int n) {
  std::normal_distribution<double> g;
  Eigen::MatrixXd A(n, n);
  for (int i = 0; i < A.size(); ++i) A.data()[i] = g(rng);
  return A * A.transpose() + n * Eigen::MatrixXd::Identity(n, n);
}

TEST(GeneralizedInverseTest, IdentityMetricsGiveThePseudoInverse) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 20; ++trial) {
    const int m = 2 + trial % 5, n = 3 + trial % 4, r = 1 + trial % std::min(m, n);
    const Eigen::MatrixXd J = RandomMatrix(rng, m, n, r);
    const auto w = WeightedInverse(J, Eigen::MatrixXd::Identity(n, n), Eigen::MatrixXd::Identity(m, m));
    const auto p = PseudoInverse(J);
    EXPECT_EQ(w.rank, r);
    EXPECT_EQ(p.rank, r);
    EXPECT_LT((w.inverse - p.inverse).norm(), 1e-8 * (1 + p.inverse.norm()));
    // And Eigen's complete orthogonal decomposition agrees with the SVD-free factorisation.
    EXPECT_LT((J * p.inverse * J - J).norm(), 1e-9 * (1 + J.norm()));
  }
}

TEST(GeneralizedInverseTest, WeightedPenroseConditions) {
  std::mt19937 rng(2);
  for (int trial = 0; trial < 20; ++trial) {
    const int m = 3 + trial % 4, n = 2 + trial % 6, r = 1 + trial % std::min(m, n);
    const Eigen::MatrixXd J = RandomMatrix(rng, m, n, r);
    const Eigen::MatrixXd Mq = RandomMetric(rng, n), Mv = RandomMetric(rng, m);
    const Eigen::MatrixXd G = WeightedInverse(J, Mq, Mv).inverse;
    const double tol = 1e-8 * (1 + J.norm() * G.norm());
    EXPECT_LT((J * G * J - J).norm(), tol * J.norm());
    EXPECT_LT((G * J * G - G).norm(), tol * G.norm());
    const Eigen::MatrixXd A = Mv * J * G, B = Mq * G * J;
    EXPECT_LT((A - A.transpose()).norm(), tol * (1 + A.norm()));  // (Mv J J#)^T = Mv J J#
    EXPECT_LT((B - B.transpose()).norm(), tol * (1 + B.norm()));  // (Mq J# J)^T = Mq J# J
  }
}

// 1B/1: change the units of the domain and range (x' = S x); with the metrics transformed
// consistently the weighted inverse transforms covariantly, the pseudo-inverse does not.
TEST(GeneralizedInverseTest, WeightedInverseIsInvariantUnderUnitScalingPseudoInverseIsNot) {
  std::mt19937 rng(3);
  const int m = 3, n = 5;
  const Eigen::MatrixXd J = RandomMatrix(rng, m, n, 3);
  const Eigen::MatrixXd Mq = RandomMetric(rng, n), Mv = RandomMetric(rng, m);
  Eigen::VectorXd sq(n), sv(m);
  sq << 1000, 1, 0.001, 57.3, 2;  // e.g. m -> mm, rad -> deg
  sv << 0.01, 100, 3;
  const Eigen::MatrixXd Sq = sq.asDiagonal(), Sv = sv.asDiagonal();
  const Eigen::MatrixXd J2 = Sv * J * Sq.inverse();
  const Eigen::MatrixXd Mq2 = Sq.inverse().transpose() * Mq * Sq.inverse();
  const Eigen::MatrixXd Mv2 = Sv.inverse().transpose() * Mv * Sv.inverse();
  const Eigen::MatrixXd G = WeightedInverse(J, Mq, Mv).inverse;
  const Eigen::MatrixXd G2 = WeightedInverse(J2, Mq2, Mv2).inverse;
  EXPECT_LT((G2 - Sq * G * Sv.inverse()).norm(), 1e-8 * (Sq * G * Sv.inverse()).norm());
  const Eigen::MatrixXd P = PseudoInverse(J).inverse, P2 = PseudoInverse(J2).inverse;
  EXPECT_GT((P2 - Sq * P * Sv.inverse()).norm(), 1e-3 * (Sq * P * Sv.inverse()).norm());
}

TEST(GeneralizedInverseTest, MetricValidation) {
  EXPECT_TRUE(ValidateMetric(Eigen::MatrixXd::Identity(3, 3), 3, "metric_domain").ok());
  EXPECT_FALSE(ValidateMetric(Eigen::MatrixXd::Identity(2, 3), 3, "metric_domain").ok());
  Eigen::MatrixXd indefinite = Eigen::MatrixXd::Identity(2, 2);
  indefinite(1, 1) = -1;
  auto e = ValidateMetric(indefinite, 2, "metric_range");
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.message().find("positive definite"), std::string::npos);
  Eigen::MatrixXd asym = Eigen::MatrixXd::Identity(2, 2);
  asym(0, 1) = 0.5;
  EXPECT_FALSE(ValidateMetric(asym, 2, "m").ok());
  Eigen::MatrixXd nan = Eigen::MatrixXd::Identity(2, 2);
  nan(0, 0) = std::nan("");
  EXPECT_FALSE(ValidateMetric(nan, 2, "m").ok());
}

}  // namespace
}  // namespace cairn::geometry
