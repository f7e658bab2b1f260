#include "cairn/sim/simulation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "cairn/planning/path_planner.h"
#include "cairn/planning/sampling_planner.h"
#include "cairn/sim/runway.h"
#include "runway_files.h"

namespace cairn::sim {

using namespace cairn::services;
using app::LoadRunway;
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

// The bundled runway's route `route` (0: the paper's, 1: end to end) with its vehicle.
SimulationScenario BundledRoute(int route) {
  auto data = LoadRunway(DefaultRunwayDir());
  EXPECT_TRUE(data) << data.message();
  SimulationScenario s;
  if (!data) return s;
  s.craters = data->craters;
  s.start = data->routes[route].start;
  s.goal = data->routes[route].goal;
  s.vehicle = data->vehicle;
  return s;
}

TEST(SimulationTest, BundledRunwayDriveWithUnexpectedObstacles) {
  auto data = LoadRunway(DefaultRunwayDir());
  ASSERT_TRUE(data) << data.message();
  SimulationScenario s = BundledRoute(1);
  s.obstacles = data->obstacles;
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

// The point of curvature-limited plans (issue "Planner benchmarks", item 3): the carrot follower
// cuts the visibility path's corners, but a Dubins plan with the vehicle's own turning radius is
// one it can drive. Both drives of the bundled runway's paper route, no obstacles: the trace
// keeps closer to the Dubins plan than to the visibility plan (largest distance, measured:
// 0.148 m against 0.545 m on 2026-12-17).
double LargestDeviation(const SimulationResult& r, const std::vector<geometry::Vec2>& plan) {
  double worst = 0;
  for (const auto& row : r.trace) {
    double d = 1e300;
    for (size_t i = 1; i < plan.size(); ++i)
      d = std::min(d, geometry::SegmentSegmentDistance(plan[i - 1], plan[i], {row.x, row.y}, {row.x, row.y}));
    worst = std::max(worst, d);
  }
  return worst;
}

TEST(SimulationTest, ADubinsPlanIsFollowedMoreCloselyThanTheVisibilityPath) {
  // The paper's route (0,0) -> (100,100) ft turns round crater corners; on the end-to-end route
  // the visibility path is nearly straight and the follower keeps within 0.06 m of it anyway.
  SimulationScenario s = BundledRoute(0);
  ASSERT_FALSE(s.craters.empty());
  const double turning = s.vehicle.wheelbase / std::tan(s.vehicle.max_steer);
  const double plan_radius = s.vehicle.radius + s.tracking_margin;
  const SimulationResult visibility = RunSimulation(s);
  ASSERT_TRUE(visibility.reached_goal) << visibility.message;
  planning::PreparedWorld world(s.craters, geometry::GrowthOptions{plan_radius + 2 * 0.02, 0.02});
  planning::SamplingPlannerOptions o;
  o.planner = "RRTstar";
  o.time_limit = 2.0;
  o.seed = 5;
  o.simplify = true;
  o.state_space = "dubins";
  o.turning_radius = 1.5 * turning;  // some slack for the follower's lag
  o.start_yaw = s.start_yaw;
  o.goal_yaw = M_PI / 4;  // arriving along the diagonal
  const planning::PathResult dubins = planning::PlanWithOmpl(world.graph().map(), s.start, s.goal, o);
  ASSERT_EQ(dubins.status, QueryStatus::kOk) << dubins.message;
  s.initial_plan = dubins.path;
  const SimulationResult curved = RunSimulation(s);
  ASSERT_TRUE(curved.reached_goal) << curved.message;
  EXPECT_GE(curved.min_crater_clearance, 0.0);
  const double d_visibility = LargestDeviation(visibility, visibility.plans.front());
  const double d_dubins = LargestDeviation(curved, dubins.path);
  EXPECT_LT(d_dubins, d_visibility) << "Dubins " << d_dubins << " m vs visibility " << d_visibility << " m";
  std::printf("largest deviation from the plan: visibility path %.3f m, Dubins plan %.3f m\n", d_visibility, d_dubins);
}

}  // namespace
}  // namespace cairn::sim
