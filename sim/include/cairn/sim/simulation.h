#pragma once
// Closed-loop simulation of path execution (Crane & Nease 2A/1 "Path execution"): plan among the
// known craters, follow the plan by carrot navigation, watch a 16-sensor ultrasonic ring for
// unexpected obstacles (stationary or moving) and replan around what it sees.
#include <string>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/perception/ultrasonic_ring.h"
#include "cairn/planning/path_follower.h"
#include "cairn/planning/path_planner.h"

namespace cairn::sim {

struct MovingObstacle {
  perception::Disc disc;  // position at t = 0
  geometry::Vec2 velocity;  // [m/s]; zero for a stationary obstacle
};

struct SimulationScenario {
  std::vector<geometry::Ring> craters;
  geometry::Vec2 start;
  double start_yaw = 0;
  geometry::Vec2 goal;
  std::vector<MovingObstacle> obstacles;  // not in the crater list; seen only by the sonar ring
  planning::VehicleParams vehicle;
  planning::CarrotParams carrot;
  perception::UltrasonicRingParams sonar;
  /// Clearance planned on top of the vehicle radius to absorb carrot-following corner cutting.
  double tracking_margin = 0.75;
  /// Echo regions are forgotten after this long, so moving obstacles do not leave walls behind.
  double echo_memory = 2.0;
  double echo_thickness = 0.4;
  /// Replan hysteresis. Echo regions grow as the vehicle closes in on an obstacle, so the detour
  /// just planned soon looks blocked too, and the next shortest path may pass on the obstacle's
  /// other side, behind the vehicle: following it meant a full loop (the bundled drive circled
  /// once, about 20 s, after a replan 1 s after the first). So a replan is kept for
  /// `commit_distance` of travel [m]; within it the vehicle replans only when the block lies
  /// within `imminent_distance` [m] along its path (the braking limit on the front sonars keeps
  /// it safe meanwhile). 2A/1 does not say how replans are sequenced; this is our choice.
  double commit_distance = 6.0;
  double imminent_distance = 2.5;
  double dt = 0.05;
  double max_time = 600;
  /// The plan to follow at first (e.g. a Dubins path from PlanWithOmpl); empty: the visibility
  /// graph's shortest path among the craters grown by vehicle radius + tracking margin.
  std::vector<geometry::Vec2> initial_plan;
};

struct TraceRow {
  double t, x, y, yaw, speed, steer, carrot_x, carrot_y;
  std::vector<double> ranges;  // one per sonar, from the latest firing
  std::string event;
};

struct SimulationResult {
  bool reached_goal = false;
  std::string message;
  std::vector<TraceRow> trace;
  std::vector<std::vector<geometry::Vec2>> plans;  // initial plan, then each replan
  double min_crater_clearance = 1e300;    // vehicle circle to nearest crater [m]
  double min_obstacle_clearance = 1e300;  // vehicle circle to nearest obstacle disc [m]
  int replans = 0;
  double time = 0;
};

SimulationResult RunSimulation(const SimulationScenario& scenario);

/// Obstacle disc at time t.
perception::Disc ObstacleAt(const MovingObstacle& obstacle, double t);

Status WriteTraceCsv(const SimulationResult& result, const std::string& path);

}  // namespace cairn::sim
