#pragma once
// Interception by an arm (Allen et al. 1991 section 5, Figure 11). The transform equation
//   Base * T6 * Tool = Obj * Grasp * Drive
// (W->S Base, S->M T6, M->T Tool; W->O Obj from vision, O->G Grasp; Drive the remaining
// approach, identity at contact) gives the T6 that puts the gripper on the object:
//   T6 = Base^-1 * Obj * Grasp * Tool^-1.
// The object's frame has x along the trajectory tangent (z up), so the gripper's yaw follows the
// tangent as 1991's joint 6 did. The earliest feasible time is the first t at which T6(t) is
// reachable (IK converges within limits), not singular, and reachable in time with the joint
// speed limit from the current configuration.
#include <Eigen/Geometry>
#include <functional>
#include <string>

#include "cairn/geometry/serial_chain.h"

namespace cairn::planning {

struct ArmInterceptProblem {
  geometry::SerialChain chain;
  Eigen::VectorXd q_now;
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();  // Base
  Eigen::Isometry3d X_MT = Eigen::Isometry3d::Identity();  // Tool
  Eigen::Isometry3d X_OG = Eigen::Isometry3d::Identity();  // Grasp
  double max_joint_speed = 1.0;  // rad/s (or m/s for prismatic joints), every joint
  double horizon = 10, dt = 0.02;
  double min_sigma = 1e-3;       // smallest singular value of J allowed at the grasp pose
};

struct ArmInterception {
  bool found = false;
  std::string reason;            // why not, when not found
  double time = 0;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  // object pose at the meeting time
  Eigen::Isometry3d T6 = Eigen::Isometry3d::Identity();    // S -> M solved from Figure 11
  Eigen::VectorXd q;                                       // joint solution
  double joint_time = 0;         // max |dq_i| / max_joint_speed
  double sigma_min = 0;          // at q
  double gripper_yaw = 0;        // object tangent heading in W
};

/// `object_at(t)` gives Obj (W -> O) at t seconds from now.
ArmInterception EarliestArmInterception(const std::function<Eigen::Isometry3d(double)>& object_at,
                                        const ArmInterceptProblem& problem);

}  // namespace cairn::planning
