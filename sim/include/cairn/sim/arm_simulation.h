#pragma once
// `cairn simulate-arm`: a redundant arm reaching a sequence of targets while spheres move through
// its workspace, avoiding them with a simulated sensor skin and the null-space controller of
// 1D/1. The skin is ray-cast: elements on each link capsule's surface look outward along their
// normals and report the range to the nearest sphere up to 0.35 m (the 1993 sensorCell range).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/geometry/serial_chain.h"
#include "cairn/perception/range_sensor_models.h"
#include "cairn/planning/null_space_avoidance.h"

namespace cairn::sim {

struct MovingSphere {
  Eigen::Vector3d center0 = Eigen::Vector3d::Zero();  // position at t = 0
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // constant drift [m/s] ...
  Eigen::Vector3d amplitude = Eigen::Vector3d::Zero();  // ... plus amplitude * sin(omega t)
  double omega = 0;
  double radius = 0.05;
  Eigen::Vector3d At(double t) const;
};

struct SkinElement {
  int link = 1;
  Eigen::Vector3d p_L, n_L;  // on the capsule surface, link frame
};

struct ArmSimConfig {
  std::string name;
  geometry::SerialChain chain;
  Eigen::VectorXd q0;
  std::vector<Eigen::Vector3d> targets;
  std::vector<MovingSphere> obstacles;
  bool planar = false;        // task = vx, vy only; skin normals in the plane
  bool skin_enabled = true;
  double dt = 0.01, duration = 20;
  double target_gain = 1.5, max_speed = 0.15, max_joint_rate = 2.0;
  double reached = 0.01;      // m: go to the next target
  int elements_per_link = 24;
  planning::AvoidanceGains gains;
};

struct ArmSimSample {
  double t;
  Eigen::VectorXd q;
  Eigen::Vector3d tool, target;
  int mode;
  double clearance;  // capsule-to-sphere surface distance, min over links and spheres
};

struct ArmSimResult {
  std::vector<ArmSimSample> trace;
  double min_clearance = 0;
  double final_task_error = 0, mean_task_error = 0;
  int targets_reached = 0;
  int steps_mode[4] = {0, 0, 0, 0};
  int skin_elements = 0;
};

/// Elements spaced along each link capsule, pointing outward (in the arm's plane when planar).
std::vector<SkinElement> MakeSkin(const geometry::SerialChain& chain, int per_link, bool planar);

/// The same elements as a 1D/1 sensor skin: sensorCells of up to 16 elements, the cells of link
/// i at addresses 32 i, 32 i + 1, ... (row i of the 32 x 32 grid) and in set i.
perception::SensorSkin MakeSensorSkin(const geometry::SerialChain& chain, int per_link, bool planar);

/// Ray-cast readings of `skin` against the spheres at time t (range >= max_range: nothing seen).
std::vector<planning::SkinReading> ReadSkin(const geometry::SerialChain& chain,
                                            const std::vector<Eigen::Isometry3d>& X_0F,
                                            const std::vector<SkinElement>& skin,
                                            const std::vector<MovingSphere>& obstacles, double t,
                                            double max_range);

ArmSimResult SimulateArm(const ArmSimConfig& config);

/// The two bundled scenarios: "planar3r" (1D/1's PUMA 600 configured planar) and "rr1207".
ArmSimConfig ArmScenario(const std::string& name);

/// CSV trace and PNG frames (every `frame_every` steps) into `dir` with prefix `stem`.
Status WriteArmSimFiles(const ArmSimConfig& config, const ArmSimResult& result, const std::string& dir,
                      const std::string& stem, int frame_every);

}  // namespace cairn::sim
