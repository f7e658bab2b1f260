#pragma once
// A ring of ultrasonic range sensors around a vehicle (Crane & Nease 2A/1: sixteen sensors,
// ~7.5 m range, all fired at 3 Hz). Each sensor reports the nearest echo within its beam cone;
// the echo's bearing inside the cone is unknown, which is what makes sonar conservative.
#include <vector>

#include "cairn/geometry/polygon.h"

namespace cairn::perception {

using geometry::Vec2;

struct Disc {
  Vec2 center;
  double radius = 0;
};

struct UltrasonicRingParams {
  int count = 16;
  double max_range = 7.5;              // [m]
  double beam_width = 2 * M_PI / 16;   // full cone angle [rad]
  double rate_hz = 3.0;
  double mount_radius = 1.2;           // sensors sit on this circle around the vehicle centre [m]
  int rays_per_beam = 5;               // cone sampled by rays for the simulated echo
};

struct UltrasonicReading {
  Vec2 p_WS;          // sensor position
  double bearing_W;   // beam axis direction in W [rad]
  double range;       // metres; >= max_range means "no echo"
};

/// Simulates one firing of the ring at vehicle pose (p_WV, yaw_WV) against disc obstacles.
std::vector<UltrasonicReading> SimulateRing(Vec2 p_WV, double yaw_WV,
                                            const UltrasonicRingParams& params,
                                            const std::vector<Disc>& obstacles);

/// The region an echo can come from: an annular sector of the beam cone between `range` and
/// `range + thickness`, as a convex-ish polygon (counter-clockwise) for the planner.
geometry::Ring EchoRegion(const UltrasonicReading& reading, const UltrasonicRingParams& params,
                          double thickness);

}  // namespace cairn::perception
