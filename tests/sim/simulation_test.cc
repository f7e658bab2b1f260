#include "cairn/sim/simulation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "cairn/sim/runway.h"

namespace cairn::sim {

using namespace cairn::services;
namespace {

using geometry::Ring;

// Sum of |heading change| along the trace [rad]: a detour around an obstacle turns by a few tenths
// of a radian each way; a loop adds 2 pi.
double TotalTurning(const SimulationResult& r) {
  double total = 0;
  for (size_t i = 1; i < r.trace.size(); ++i)
    total += std::abs(std::remainder(r.trace[i].yaw - r.trace[i - 1].yaw, 2 * M_PI));
  return total;
}

// First pair of non-adjacent trace segments (rows about 0.2 m apart) that cross, or -1.
double FirstSelfCrossingTime(const SimulationResult& r) {
  std::vector<geometry::Vec2> p;
  std::vector<double> t;
  for (const auto& row : r.trace) {
    if (!p.empty() && geometry::Distance(p.back(), {row.x, row.y}) < 0.2) continue;
    p.push_back({row.x, row.y});
    t.push_back(row.t);
  }
  for (size_t i = 0; i + 1 < p.size(); ++i)
    for (size_t j = i + 2; j + 1 < p.size(); ++j)
      if (geometry::SegmentSegmentDistance(p[i], p[i + 1], p[j], p[j + 1]) < 1e-12) return t[j];
  return -1;
}

SimulationScenario TwoCraters() {
  SimulationScenario s;
  s.craters = {Ring{{10, -4}, {16, -4}, {16, 3}, {13, 1}, {10, 3}},  // concave
               Ring{{24, -2}, {30, -2}, {30, 6}, {24, 6}}};
  s.start = {0, 0};
  s.goal = {40, 2};
  return s;
}

TEST(SimulationTest, ReachesGoalWithoutEnteringCraters) {
  const SimulationResult r = RunSimulation(TwoCraters());
  EXPECT_TRUE(r.reached_goal) << r.message;
  EXPECT_GE(r.min_crater_clearance, 0.0);
  EXPECT_EQ(r.replans, 0);
  ASSERT_FALSE(r.trace.empty());
  EXPECT_NEAR(r.trace.back().x, 40, 0.5);
}

TEST(SimulationTest, AvoidsAStationaryObstacleOnThePath) {
  SimulationScenario s;
  s.start = {0, 0};
  s.goal = {40, 0};
  s.obstacles = {{{{20, 0}, 0.8}, {0, 0}}};
  const SimulationResult r = RunSimulation(s);
  EXPECT_TRUE(r.reached_goal) << r.message;
  EXPECT_GE(r.replans, 1);
  EXPECT_GT(r.min_obstacle_clearance, 0.0);
}

// A walker timed to meet the vehicle: from a blind drive, find when the vehicle passes x = 34
// and start the walker so that it arrives at exactly that point at that time.
SimulationScenario Crossing() {
  SimulationScenario s = TwoCraters();
  const SimulationResult blind = RunSimulation(s);
  double t_meet = 0, y_meet = 0;
  for (const auto& row : blind.trace) {
    if (row.x >= 34.0) {
      t_meet = row.t;
      y_meet = row.y;
      break;
    }
  }
  const double speed = 0.8;
  s.obstacles = {{{{34, y_meet - speed * t_meet}, 0.5}, {0, speed}}};
  return s;
}

TEST(SimulationTest, AvoidsAMovingObstacle) {
  const SimulationResult r = RunSimulation(Crossing());
  EXPECT_TRUE(r.reached_goal) << r.message;
  EXPECT_GT(r.min_obstacle_clearance, 0.0);
  EXPECT_GE(r.min_crater_clearance, 0.0);
}

TEST(SimulationTest, CrossingScenarioCollidesWhenTheSonarIsBlind) {
  // Control for the test above: with no sonar the walker does hit the vehicle, so the
  // avoidance test is not passing by luck of timing.
  SimulationScenario s = Crossing();
  s.sonar.max_range = 0.01;
  const SimulationResult r = RunSimulation(s);
  EXPECT_LT(r.min_obstacle_clearance, 0.0);
}

TEST(SimulationTest, BundledRunwayDriveWithUnexpectedObstacles) {
  std::string error;
  auto data = LoadRunway(DefaultRunwayDir(), &error);
  ASSERT_TRUE(data) << error;
  SimulationScenario s;
  s.craters = data->craters;
  s.start = data->routes[1].start;
  s.goal = data->routes[1].goal;
  s.obstacles = data->obstacles;
  s.vehicle = data->vehicle;
  const SimulationResult r = RunSimulation(s);
  EXPECT_TRUE(r.reached_goal) << r.message;
  EXPECT_GE(r.min_crater_clearance, 0.0);
  EXPECT_GT(r.min_obstacle_clearance, 0.0);
  EXPECT_GE(r.replans, 1);
  // Replan hysteresis: the detour is kept, not flipped behind the vehicle into a loop (the drive
  // used to circle once for about 20 s after its second replan, 1 s after the first).
  EXPECT_LT(TotalTurning(r), M_PI) << "replans " << r.replans;
  EXPECT_LT(FirstSelfCrossingTime(r), 0) << "the trace crosses itself";
  EXPECT_LT(r.time, 100.0);
}

}  // namespace
}  // namespace cairn::sim
