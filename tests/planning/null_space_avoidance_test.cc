#include "cairn/planning/null_space_avoidance.h"

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <Eigen/SVD>
#include <random>

#include "cairn/geometry/arm_presets.h"
#include "cairn/geometry/polygon.h"
#include "cairn/planning/arm_world.h"

namespace cairn::planning {
namespace {

using geometry::SerialChain;

Eigen::VectorXd Q7() {
  Eigen::VectorXd q(7);
  q << 0.3, 0.7, -0.2, 1.1, 0.4, -0.6, 0.2;
  return q;
}

ObstaclePoint PointOnLink(const SerialChain& c, const Eigen::VectorXd& q, int link, double distance) {
  const auto X = geometry::FramePoses(c, q);
  ObstaclePoint o;
  o.link = link;
  o.p_0 = 0.5 * (X[link - 1].translation() + X[link].translation()) + Eigen::Vector3d(0, 0, 0.001 * link);
  o.obstacle_0 = o.p_0 + Eigen::Vector3d(0.6, -0.3, 0.74).normalized() * distance;
  o.distance = distance;
  return o;
}

TEST(NullSpace, WidePseudoInverseMatchesCompleteOrthogonalDecomposition) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int m = 1; m <= 6; ++m) {
    Eigen::MatrixXd A = Eigen::MatrixXd::NullaryExpr(m, 7, [&] { return u(rng); });
    if (m > 2) A.row(m - 1) = A.row(0) + A.row(1);  // rank deficient
    const Eigen::MatrixXd ref = A.completeOrthogonalDecomposition().pseudoInverse();
    EXPECT_LT((WidePseudoInverse(A) - ref).norm(), 1e-8) << "m=" << m;
  }
}

TEST(NullSpace, Mode1IsThePseudoInverseSolution) {
  const auto c = geometry::RoboticsResearch1207();
  const Eigen::Vector3d xe(0.05, -0.02, 0.03);
  const auto s = ComputeNullSpaceStep(c, Q7(), xe, TaskKind::kPosition, {}, {});
  EXPECT_EQ(s.mode, AvoidanceMode::kMoveToGoal);
  const Eigen::MatrixXd Je = geometry::Jacobian(c, Q7(), 7, 0).topRows(3);
  EXPECT_LT((s.qdot - Je.completeOrthogonalDecomposition().pseudoInverse() * xe).norm(), 1e-10);
  EXPECT_LT(s.task_residual, 1e-10);
}

// Mode 2 (eq. 8): the end-effector velocity stays exact, and the obstacle point's velocity matches
// the request along every direction the redundancy can reach without damping.
TEST(NullSpace, Mode2KeepsTheTaskAndMovesTheObstaclePointAsRequested) {
  const auto c = geometry::RoboticsResearch1207();
  const AvoidanceGains g;
  const Eigen::Vector3d xe(0.05, -0.02, 0.03);
  const auto X = geometry::FramePoses(c, Q7());
  const Eigen::MatrixXd Je = geometry::Jacobian(c, Q7(), 7, 0).topRows(3);
  const Eigen::MatrixXd N = Eigen::MatrixXd::Identity(7, 7) - WidePseudoInverse(Je) * Je;
  int checked = 0;
  for (int link = 2; link <= 7; ++link) {
    const auto o = PointOnLink(c, Q7(), link, 0.2);
    const auto s = ComputeNullSpaceStep(c, Q7(), xe, TaskKind::kPosition, {o}, g);
    EXPECT_EQ(s.mode, AvoidanceMode::kUseRedundancy);
    EXPECT_LT(s.task_residual, 1e-9);
    const Eigen::MatrixXd Jo = geometry::PointJacobian(c, X, link, o.p_0);
    const Eigen::Vector3d v = Jo * s.qdot;
    const Eigen::Vector3d xo = g.avoid_speed * (g.sensing_range - 0.2) / g.sensing_range *
                               (o.p_0 - o.obstacle_0).normalized();
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(Jo * N, Eigen::ComputeFullU);
    for (int i = 0; i < 3; ++i)
      if (svd.singularValues()[i] >= g.damping_sigma) {
        EXPECT_NEAR(svd.matrixU().col(i).dot(v - xo), 0, 1e-9) << "link " << link << " direction " << i;
        ++checked;
      }
  }
  EXPECT_GE(checked, 6);
}

// Without damping, a full-rank [Jo (I - Je+ Je)] reproduces the requested velocity exactly (eq. 8).
TEST(NullSpace, UndampedFullRankObstacleVelocityIsExact) {
  const auto c = geometry::RoboticsResearch1207();
  AvoidanceGains g;
  g.damping_sigma = 0;
  const Eigen::Vector3d xe(0.05, -0.02, 0.03);
  const auto o = PointOnLink(c, Q7(), 5, 0.2);
  const auto s = ComputeNullSpaceStep(c, Q7(), xe, TaskKind::kPosition, {o}, g);
  const auto X = geometry::FramePoses(c, Q7());
  const Eigen::Vector3d v = geometry::PointJacobian(c, X, 5, o.p_0) * s.qdot;
  const Eigen::Vector3d xo = g.avoid_speed * (g.sensing_range - 0.2) / g.sensing_range *
                             (o.p_0 - o.obstacle_0).normalized();
  EXPECT_LT((v - xo).norm(), 1e-8);
  EXPECT_LT(s.task_residual, 1e-9);
  // Damped, the rates stay bounded (the undamped ones are large because sigma_3 is small).
  const auto d = ComputeNullSpaceStep(c, Q7(), xe, TaskKind::kPosition, {o}, AvoidanceGains{});
  EXPECT_LT(d.qdot.norm(), s.qdot.norm());
  EXPECT_LT(d.task_residual, 1e-9);
}

TEST(NullSpace, Mode2WithSeveralPointsAndAPoseTaskStillKeepsTheTask) {
  const auto c = geometry::RoboticsResearch1207();
  Eigen::VectorXd xe(6);
  xe << 0.02, 0.01, -0.03, 0.1, -0.05, 0.02;
  std::vector<ObstaclePoint> pts;
  for (int link = 2; link <= 7; ++link) pts.push_back(PointOnLink(c, Q7(), link, 0.1 + 0.03 * link));
  const auto s = ComputeNullSpaceStep(c, Q7(), xe, TaskKind::kPose, pts, {});
  EXPECT_EQ(s.mode, AvoidanceMode::kUseRedundancy);
  EXPECT_EQ(s.obstacles_used, 6);
  EXPECT_LT(s.task_residual, 1e-9);
}

TEST(NullSpace, Mode3GivesUpTheTaskToMoveAway) {
  const auto c = geometry::Puma600Planar();
  Eigen::VectorXd q(3);
  q << 0.4, 0.9, -0.5;
  const Eigen::Vector3d xe(0.05, 0.05, 0);
  const auto o_far = PointOnLink(c, q, 2, 0.2), o_near = PointOnLink(c, q, 2, 0.02);
  const auto far = ComputeNullSpaceStep(c, q, xe, TaskKind::kPosition, {o_far}, {});
  const auto near = ComputeNullSpaceStep(c, q, xe, TaskKind::kPosition, {o_near}, {});
  EXPECT_EQ(far.mode, AvoidanceMode::kUseRedundancy);
  EXPECT_EQ(near.mode, AvoidanceMode::kAvoid);
  EXPECT_LT(far.task_residual, 1e-9);
  EXPECT_GT(near.task_residual, 1e-3);
  const auto X = geometry::FramePoses(c, q);
  const Eigen::Vector3d away = (o_near.p_0 - o_near.obstacle_0).normalized();
  const Eigen::Vector3d v_near = geometry::PointJacobian(c, X, 2, o_near.p_0) * near.qdot;
  const Eigen::Vector3d v_far = geometry::PointJacobian(c, X, 2, o_near.p_0) * far.qdot;
  EXPECT_GT(v_near.dot(away), v_far.dot(away));
}

TEST(NullSpace, SkinReadingsBecomeObstaclePoints) {
  const auto c = geometry::Puma600Planar();
  Eigen::VectorXd q(3);
  q << 0.4, 0.9, -0.5;
  const auto X = geometry::FramePoses(c, q);
  SkinReading r;
  r.link = 2;
  r.p_L = Eigen::Vector3d(-0.2, 0.04, 0);
  r.n_L = Eigen::Vector3d(0, 2, 0);  // normalised inside
  r.range = 0.1;
  SkinReading none = r;
  none.range = 0.35;  // at max range: nothing seen
  const auto pts = ObstaclePointsFromSkin(c, X, {r, none}, 0.35);
  ASSERT_EQ(pts.size(), 1u);
  EXPECT_LT((pts[0].p_0 - X[2] * r.p_L).norm(), 1e-12);
  EXPECT_NEAR((pts[0].obstacle_0 - pts[0].p_0).norm(), 0.1, 1e-12);
  EXPECT_NEAR((pts[0].obstacle_0 - pts[0].p_0).dot(X[2].linear().col(1)), 0.1, 1e-12);
}

TEST(NullSpace, ValidationRejectsBadInput) {
  const auto c = geometry::Puma600Planar();
  const Eigen::Vector3d q(0.1, 0.2, 0.3), xe(0, 0, 0);
  EXPECT_TRUE(ValidateAvoidance(c, q, xe, TaskKind::kPosition, {}, {}).ok());
  EXPECT_FALSE(ValidateAvoidance(c, q, Eigen::VectorXd::Zero(6), TaskKind::kPosition, {}, {}).ok());
  EXPECT_FALSE(ValidateAvoidance(c, Eigen::Vector2d(0, 0), xe, TaskKind::kPosition, {}, {}).ok());
  ObstaclePoint bad;
  bad.link = 4;
  EXPECT_FALSE(ValidateAvoidance(c, q, xe, TaskKind::kPosition, {bad}, {}).ok());
  bad.link = 1;
  bad.distance = NAN;
  EXPECT_FALSE(ValidateAvoidance(c, q, xe, TaskKind::kPosition, {bad}, {}).ok());
  AvoidanceGains g;
  g.threshold = 0.5;
  EXPECT_FALSE(ValidateAvoidance(c, q, xe, TaskKind::kPosition, {}, g).ok());
  SerialChain empty;
  EXPECT_FALSE(ValidateAvoidance(empty, Eigen::VectorXd(), Eigen::VectorXd(3), TaskKind::kPosition, {}, {}).ok());
}

// FCL's capsule-sphere nearest points agree with the analytic segment distance.
TEST(ArmWorld, CapsuleSphereDistancesMatchGeometry) {
  auto c = geometry::Puma600Planar();
  Eigen::VectorXd q(3);
  q << 0.4, 0.9, -0.5;
  const auto X = geometry::FramePoses(c, q);
  ArmWorld world;
  const Eigen::Vector3d center(0.5, 0.6, 0.1);
  world.AddSphere({center, 0.05});
  const auto pts = world.ObstaclePoints(c, X, 10.0);
  ASSERT_EQ(pts.size(), 3u);
  for (const auto& o : pts) {
    const Eigen::Vector3d a = X[o.link - 1].translation(), b = X[o.link].translation();
    const double t = std::clamp((center - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    const double d = (a + t * (b - a) - center).norm() - 0.05 - c.capsules[o.link - 1].radius;
    EXPECT_NEAR(o.distance, d, 1e-6) << "link " << o.link;
    EXPECT_NEAR((o.p_0 - o.obstacle_0).norm(), d, 1e-6);
    EXPECT_NEAR((o.obstacle_0 - center).norm(), 0.05, 1e-6);
  }
  EXPECT_NEAR(world.MinClearance(c, X), std::min({pts[0].distance, pts[1].distance, pts[2].distance}), 1e-12);
  EXPECT_FALSE(world.LoadOctree("/nonexistent.bt").ok());
}

}  // namespace
}  // namespace cairn::planning

namespace cairn::planning {
namespace {

// A concave crater column as an FCL mesh: the clearance of a capsule above it and beside its notch.
TEST(ArmWorld, CraterColumnDistances) {
  geometry::SerialChain c;
  c.joints = {{geometry::JointType::kRevolute, 0, 0, 1.0, 0}};
  c.capsules = {{0.05}};
  ArmWorld world;
  // An L-shaped (concave) crater from z = -0.5 to 0; the arm's link lies 0.3 m above it.
  world.AddPrism({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}, -0.5, 0.0);
  auto X = geometry::FramePoses(c, Eigen::VectorXd::Zero(1));
  for (auto& x : X) x.translation() += Eigen::Vector3d(0.2, 0.5, 0.3);
  EXPECT_NEAR(world.MinClearance(c, X), 0.3 - 0.05, 1e-6);
  // In the notch (outside the L, x in (1, 2), y in (1, 2)) at z = -0.25, link from (1.5, 1.2) to
  // (1.5, 2.2): the nearest wall is y = 1, 0.2 m from the link's start; the inner wall x = 1 is 0.5 m.
  X = geometry::FramePoses(c, Eigen::VectorXd::Constant(1, M_PI / 2));
  for (auto& x : X) x.translation() += Eigen::Vector3d(1.5, 1.2, -0.25);
  EXPECT_NEAR(world.MinClearance(c, X), 0.2 - 0.05, 1e-6);
}

TEST(Polygon, EarClippingCoversTheArea) {
  const geometry::Ring l_shape = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  for (const auto& ring : {l_shape, geometry::Ring(l_shape.rbegin(), l_shape.rend())}) {
    const auto tris = geometry::TriangulateSimplePolygon(ring);
    ASSERT_EQ(tris.size(), ring.size() - 2);
    double area = 0;
    for (const auto& t : tris) {
      const auto a = ring[t[0]], b = ring[t[1]], p = ring[t[2]];
      const double s = 0.5 * ((b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x));
      EXPECT_GT(s, 0);  // counter-clockwise
      area += s;
    }
    EXPECT_NEAR(area, 3.0, 1e-12);
  }
}

}  // namespace
}  // namespace cairn::planning
