#pragma once
// Path execution by "carrot navigation" (Crane & Nease 2A/1, "Path execution"): a carrot point
// lies on the planned path; a PID on the heading error steers towards it; once the vehicle is
// within `carrot_reach` (7 ft in the paper) the carrot moves further along the path. Speed obeys
// the curvature limit V <= sqrt(a_max * R) (1D/3) and a braking-distance limit to the goal.
#include <vector>

#include "cairn/geometry/vec2.h"

namespace cairn::planning {

using geometry::Vec2;

/// Kinematic bicycle (front-wheel steering) in the runway frame W.
struct VehicleState {
  Vec2 p_WV;          // rear-axle centre
  double yaw_WV = 0;  // heading [rad] from the W x axis
  double speed = 0;   // [m/s]
};

struct VehicleParams {
  double wheelbase = 1.9;          // Kawasaki Mule class [m]
  double max_steer = 0.6;          // [rad]
  double max_speed = 2.2;          // 5 mph: the ultrasonic ring's safe limit (2A/1) [m/s]
  double max_accel = 0.8;          // [m/s^2]
  double max_brake = 2.0;          // [m/s^2]
  double max_lateral_accel = 0.8;  // a_max in V <= sqrt(a_max R) [m/s^2]
  double radius = 1.7;             // circle circumscribing the vehicle [m]
};

struct CarrotParams {
  double carrot_reach = 2.1336;  // 7 ft
  double carrot_step = 0.25;     // how far the carrot moves per advance [m]
  double kp = 1.6, ki = 0.0, kd = 0.15;
  double goal_tolerance = 0.3;  // [m]
};

struct FollowerCommand {
  double steer = 0;        // [rad]
  double target_speed = 0; // [m/s]
  Vec2 carrot;
  bool done = false;
};

/// Integrates the kinematic bicycle for dt with the commanded steering and speed (acceleration
/// limited).
VehicleState StepVehicle(const VehicleState& state, double steer, double target_speed,
                         const VehicleParams& params, double dt);

class CarrotFollower {
 public:
  CarrotFollower(VehicleParams vehicle, CarrotParams carrot);

  /// Replaces the path (e.g. after a replan); the carrot restarts at the path's beginning.
  void SetPath(std::vector<Vec2> path);
  const std::vector<Vec2>& path() const { return path_; }
  /// Remaining path from the carrot onwards (carrot first).
  std::vector<Vec2> RemainingPath() const;

  FollowerCommand Update(const VehicleState& state, double dt);

 private:
  Vec2 PointAt(double s) const;
  double length_ = 0;
  double carrot_s_ = 0;
  double integral_ = 0, last_error_ = 0;
  bool has_last_error_ = false;
  VehicleParams vehicle_;
  CarrotParams carrot_;
  std::vector<Vec2> path_;
  std::vector<double> cumulative_;
};

}  // namespace cairn::planning
