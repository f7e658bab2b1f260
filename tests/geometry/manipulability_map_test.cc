#include "cairn/geometry/manipulability_map.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>

#include "cairn/geometry/arm_presets.h"

namespace cairn::geometry {
namespace {

const Eigen::Vector3d kBi = Eigen::Vector3d(1, 0, 1).normalized();  // 2B/2: b_i = [0.707, 0, 0.707]

TEST(LaserTracker, AnalyticJacobianMatchesNumeric) {
  for (double t1 : {-1.2, 0.1, 0.9})
    for (double t2 : {-0.6, 0.05, 0.4}) {
      const Eigen::Vector3d q(1.3, t1, t2);
      const Eigen::Matrix3d J = LaserTrackerJacobian(q, kBi);
      for (int k = 0; k < 3; ++k) {
        Eigen::Vector3d qp = q, qm = q;
        qp[k] += 1e-6;
        qm[k] -= 1e-6;
        const Eigen::Vector3d col = (LaserTrackerPosition(qp, kBi) - LaserTrackerPosition(qm, kBi)) / 2e-6;
        EXPECT_LT((J.col(k) - col).norm(), 1e-8);
      }
    }
}

// 2B/2 eq. 5.2 prints the singular curve as tan(theta2) + cos(theta1) = 0. For this model the
// Jacobian vanishes on tan(theta2) = cos(theta1) instead (sign error), where the reflected beam
// grazes the mirror; the printed curve is a regular region.
TEST(LaserTracker, SingularCurveHasTheOppositeSignOfEq5_2) {
  for (double t1 : {-1.2, -0.5, 0.0, 0.4, 1.0}) {
    const double t2_true = std::atan(std::cos(t1)), t2_printed = std::atan(-std::cos(t1));
    const double det_true = LaserTrackerJacobian({1, t1, t2_true}, kBi).determinant();
    const double det_printed = LaserTrackerJacobian({1, t1, t2_printed}, kBi).determinant();
    EXPECT_LT(std::abs(det_true), 1e-12) << "theta1 " << t1;
    EXPECT_GT(std::abs(det_printed), 1e-2) << "theta1 " << t1;
  }
}

TEST(JointGridMap, LaserTrackerMapFindsTheCurve) {
  JointGridSpec spec;
  spec.joint_i = 1;
  spec.joint_j = 2;
  spec.lo_i = -M_PI / 2, spec.hi_i = M_PI / 2, spec.lo_j = -M_PI / 4, spec.hi_j = M_PI / 4;
  spec.cells_i = spec.cells_j = 100;
  const auto map = ComputeJointGridMap([](const Eigen::VectorXd& q) { return Eigen::MatrixXd(LaserTrackerJacobian(q, kBi)); },
                                       Eigen::Vector3d(1, 0, 0), spec);
  ASSERT_GT(map.singular_cells.size(), 50u);
  const double di = M_PI / 100, dj = M_PI / 2 / 100;
  for (auto [a, b] : map.singular_cells) {
    const double t1 = spec.lo_i + (a + 0.5) * di, t2 = spec.lo_j + (b + 0.5) * dj;
    EXPECT_LT(std::abs(t2 - std::atan(std::cos(t1))), 2.5 * std::max(di, dj)) << t1 << " " << t2;
  }
}

// A planar 2R arm (the first two links of the planar PUMA) is singular exactly at theta2 = 0, pi.
TEST(JointGridMap, Planar2RSingularAtStretchedAndFolded) {
  SerialChain c = Puma600Planar();
  c.joints.pop_back();
  c.limits.clear();
  c.capsules.clear();
  JointGridSpec spec;
  spec.cells_i = spec.cells_j = 90;
  spec.measure = DexterityMeasure::kManipulability;
  const auto map = ComputeJointGridMap(ChainTaskJacobian(c, {0, 1}), Eigen::Vector2d::Zero(), spec);
  ASSERT_FALSE(map.singular_cells.empty());
  const double dj = 2 * M_PI / 90;
  for (auto [a, b] : map.singular_cells) {
    const double t2 = -M_PI + (b + 0.5) * dj;
    EXPECT_LT(std::min({std::abs(t2), std::abs(std::abs(t2) - M_PI)}), 1.01 * dj) << t2;
  }
  // Manipulability of a 2R arm is a1 a2 |sin theta2| (Yoshikawa).
  EXPECT_NEAR(map.value(30, 7), 0.432 * 0.432 * std::abs(std::sin(-M_PI + 30.5 * dj)), 1e-12);
}

TEST(ReachableSet, SamplesStayWithinReach) {
  const auto c = RoboticsResearch1207();
  const auto s = SampleReachableSet(c, {0, 1, 2}, DexterityMeasure::kManipulability, 2000, 5);
  ASSERT_EQ(s.size(), 2000u);
  for (const auto& p : s) {
    EXPECT_LE((p.p_0 - Eigen::Vector3d(0, 0, 0.35)).norm(), 0.45 + 0.45 + 0.12 + 1e-9);
    EXPECT_GE(p.value, 0);
  }
  EXPECT_EQ(SampleReachableSet(c, {0, 1, 2}, DexterityMeasure::kManipulability, 10, 5)[3].p_0,
            s[3].p_0);  // seeded
}

}  // namespace
}  // namespace cairn::geometry
