#include "cairn/planning/interception.h"

#include <gtest/gtest.h>

namespace cairn::planning {
namespace {

TEST(InterceptionTest, EarliestMeetingIsFeasibleAndTight) {
  // Object moving along +x at 0.2 m/s from (1, 0, 0); robot at the origin, 0.5 m/s.
  auto object = [](double t) { return Eigen::Vector3d(1 + 0.2 * t, 0, 0); };
  const Interception i = EarliestInterception(object, Eigen::Vector3d::Zero(), 0.5, 10);
  ASSERT_TRUE(i.found);
  EXPECT_NEAR(i.time, 1.0 / 0.3, 1e-5);  // 1 + 0.2 t = 0.5 t
  EXPECT_LE(i.robot_speed, 0.5 + 1e-6);
  // Slightly earlier is out of reach.
  EXPECT_GT((object(i.time - 1e-3)).norm(), 0.5 * (i.time - 1e-3));
}

TEST(InterceptionTest, OutOfReachAndBadInput) {
  auto runaway = [](double t) { return Eigen::Vector3d(1 + 1.0 * t, 0, 0); };
  EXPECT_FALSE(EarliestInterception(runaway, Eigen::Vector3d::Zero(), 0.5, 20).found);
  EXPECT_FALSE(EarliestInterception(runaway, Eigen::Vector3d::Zero(), 0.0, 20).found);
  EXPECT_TRUE(EarliestInterception(runaway, Eigen::Vector3d(1, 0, 0), 0.1, 1).found);  // already there
}

}  // namespace
}  // namespace cairn::planning
