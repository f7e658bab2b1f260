#pragma once
// Interception of a moving object by a speed-limited point robot (Allen et al. 1991, section 5:
// "where can I meet it"): the earliest time t at which the robot, leaving now at up to max_speed,
// can be where the predicted object is at t.
#include <Eigen/Core>
#include <functional>

namespace cairn::planning {

struct Interception {
  bool found = false;
  double time = 0;            // seconds from now
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  double robot_speed = 0;     // speed needed: distance / time (<= max_speed)
};

/// Scans [0, horizon] in steps of `dt` for the first t with |object(t) - robot| <= max_speed t,
/// then bisects to 1e-6 s. Not found if the object stays out of reach within the horizon.
Interception EarliestInterception(const std::function<Eigen::Vector3d(double)>& object_at,
                                  const Eigen::Vector3d& robot, double max_speed, double horizon,
                                  double dt = 0.01);

}  // namespace cairn::planning
