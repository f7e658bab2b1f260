#include "cairn/planning/arm_world.h"

#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include <random>

namespace cairn::planning {
namespace {

geometry::SerialChain OneLink(double length) {
  geometry::SerialChain c;
  c.joints.push_back({geometry::JointType::kRevolute, 0, 0, length, 0});
  return c;
}

// The closed-form sphere distance equals FCL's capsule-sphere distance wherever they are apart,
// on seeded random placements (the property that lets spheres bypass FCL's EPA).
TEST(ArmWorld, SphereDistanceEqualsFclWhenSeparated) {
  std::mt19937 rng(1991);
  std::uniform_real_distribution<double> u(-2, 2), ur(0.01, 0.5);
  int compared = 0;
  for (int k = 0; k < 300; ++k) {
    const Eigen::Vector3d a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    const SphereObstacle s{{u(rng), u(rng), u(rng)}, ur(rng)};
    const double r = 0.04;
    std::vector<Eigen::Isometry3d> X_0F(2, Eigen::Isometry3d::Identity());
    X_0F[0].translation() = a;
    X_0F[1].translation() = b;
    ArmWorld world;
    world.AddSphere(s);
    const auto points = world.ObstaclePoints(OneLink((b - a).norm()), X_0F, 1e9, r);
    ASSERT_EQ(points.size(), 1u);
    // FCL reference: capsule along z in its own frame, centred between a and b.
    const double len = (b - a).norm();
    fcl::Transform3d X = fcl::Transform3d::Identity();
    X.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), (b - a) / len).toRotationMatrix();
    X.translation() = 0.5 * (a + b);
    fcl::CollisionObjectd capsule(std::make_shared<fcl::Capsuled>(r, len), X);
    fcl::Transform3d Xs = fcl::Transform3d::Identity();
    Xs.translation() = s.center_0;
    fcl::CollisionObjectd sphere(std::make_shared<fcl::Sphered>(s.radius), Xs);
    fcl::DistanceRequestd request(true);
    fcl::DistanceResultd result;
    fcl::distance(&capsule, &sphere, request, result);
    if (result.min_distance <= 1e-6) continue;  // touching or penetrating: FCL's unsigned answer is -1
    ++compared;
    EXPECT_NEAR(points[0].distance, result.min_distance, 1e-9) << "k=" << k;
    EXPECT_NEAR((points[0].p_0 - points[0].obstacle_0).norm(), points[0].distance, 1e-9);
  }
  EXPECT_GT(compared, 200);
}

// Deep inside a huge sphere the clearance is the signed depth, at once (FCL's EPA took seconds
// here for a 100 m sphere and never finished for 1000 m).
TEST(ArmWorld, HugeSpherePenetrationIsSignedAndExact) {
  std::vector<Eigen::Isometry3d> X_0F(2, Eigen::Isometry3d::Identity());
  X_0F[1].translation() = Eigen::Vector3d(1, 0, 0);
  ArmWorld world;
  world.AddSphere({{0.5, 0, 0}, 1000});
  const auto points = world.ObstaclePoints(OneLink(1), X_0F, 1e9, 0.05);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_NEAR(points[0].distance, -1000.05, 1e-9);
}

}  // namespace
}  // namespace cairn::planning
