#include "cairn/sim/arm_simulation.h"

#include <gtest/gtest.h>

#include "cairn/geometry/arm_presets.h"

namespace cairn::sim {

namespace {

// The property 1D/1 is about: with the skin on, no link ever touches a moving obstacle; with it
// off, the same scenario collides (so the check can fail).
class ArmScenarioTest : public ::testing::TestWithParam<std::string> {};

TEST_P(ArmScenarioTest, SkinKeepsClearancePositiveAndWithoutItTheArmIsHit) {
  ArmSimConfig cfg = ArmScenario(GetParam());
  const ArmSimResult on = SimulateArm(cfg);
  EXPECT_GT(on.min_clearance, 0.0) << GetParam();
  EXPECT_EQ(on.targets_reached, static_cast<int>(cfg.targets.size())) << GetParam();
  EXPECT_GT(on.steps_mode[2] + on.steps_mode[3], 0);  // the skin did something
  cfg.skin_enabled = false;
  const ArmSimResult off = SimulateArm(cfg);
  EXPECT_LT(off.min_clearance, 0.0) << GetParam();
  EXPECT_EQ(off.steps_mode[2] + off.steps_mode[3], 0);
}

INSTANTIATE_TEST_SUITE_P(Arms, ArmScenarioTest, ::testing::Values("planar3r", "rr1207"));

TEST(Skin, RayCastReadsTheDistanceToASphereAhead) {
  const auto c = geometry::Puma600Planar();
  const Eigen::Vector3d q(0.0, 0.0, 0.0);
  const auto X = geometry::FramePoses(c, q);
  const auto skin = MakeSkin(c, 24, true);
  ASSERT_FALSE(skin.empty());
  // Link 1 lies on the x axis; a sphere 0.2 m above its middle.
  MovingSphere s;
  s.center0 = Eigen::Vector3d(0.216, 0.25, 0);
  s.radius = 0.03;
  const auto readings = ReadSkin(c, X, skin, {s}, 0.0, 0.35);
  ASSERT_FALSE(readings.empty());
  double best = 1e9;
  for (const auto& r : readings) best = std::min(best, r.range);
  // Element on the capsule surface (radius 0.05) straight below the sphere: 0.25 - 0.05 - 0.03.
  EXPECT_NEAR(best, 0.17, 0.01);
  s.center0.y() = 0.6;  // out of range
  EXPECT_TRUE(ReadSkin(c, X, skin, {s}, 0.0, 0.35).empty());
}

}  // namespace
}  // namespace cairn::sim
