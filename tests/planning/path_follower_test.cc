#include "cairn/planning/path_follower.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cairn::planning {
namespace {

TEST(StepVehicleTest, StraightAndTurning) {
  VehicleParams p;
  VehicleState s{{0, 0}, 0.0, 1.0};
  for (int i = 0; i < 100; ++i) s = StepVehicle(s, 0.0, 1.0, p, 0.01);
  EXPECT_NEAR(s.p_WV.x, 1.0, 1e-9);
  EXPECT_NEAR(s.p_WV.y, 0.0, 1e-12);
  // Constant steering: a circle of radius L / tan(steer).
  VehicleState c{{0, 0}, 0.0, 1.0};
  const double steer = 0.3, radius = p.wheelbase / std::tan(steer);
  for (int i = 0; i < 2000; ++i) c = StepVehicle(c, steer, 1.0, p, 0.001);
  EXPECT_NEAR(std::hypot(c.p_WV.x, c.p_WV.y - radius), radius, 1e-3);
}

TEST(StepVehicleTest, AccelerationIsLimited) {
  VehicleParams p;
  VehicleState s{{0, 0}, 0.0, 0.0};
  s = StepVehicle(s, 0.0, 10.0, p, 0.5);
  EXPECT_NEAR(s.speed, p.max_accel * 0.5, 1e-12);
}

TEST(CarrotFollowerTest, FollowsAnLShapedPathToTheGoal) {
  VehicleParams vehicle;
  CarrotFollower follower(vehicle, CarrotParams{});
  follower.SetPath({{0, 0}, {20, 0}, {20, 20}});
  VehicleState s{{0, 0}, 0.0, 0.0};
  double max_deviation = 0, max_lateral = 0;
  bool done = false;
  for (int i = 0; i < 20000 && !done; ++i) {
    const FollowerCommand cmd = follower.Update(s, 0.05);
    done = cmd.done;
    // Lateral acceleration bound of 1D/3: v^2 * curvature <= a_max (commanded).
    const double curvature = std::abs(std::tan(cmd.steer)) / vehicle.wheelbase;
    max_lateral = std::max(max_lateral, cmd.target_speed * cmd.target_speed * curvature);
    s = StepVehicle(s, cmd.steer, cmd.target_speed, vehicle, 0.05);
    const double dev = std::min(std::abs(s.p_WV.y) + (s.p_WV.x > 20.5 ? 1e9 : 0.0),
                                std::abs(s.p_WV.x - 20.0) + (s.p_WV.y < -0.5 ? 1e9 : 0.0));
    max_deviation = std::max(max_deviation, dev);
  }
  EXPECT_TRUE(done);
  EXPECT_LT(std::hypot(s.p_WV.x - 20, s.p_WV.y - 20), CarrotParams{}.goal_tolerance + 1e-9);
  EXPECT_LT(max_deviation, 0.75);  // corner cutting stays inside the planning margin
  EXPECT_LE(max_lateral, vehicle.max_lateral_accel + 0.05 + 1e-9);
}

}  // namespace
}  // namespace cairn::planning
