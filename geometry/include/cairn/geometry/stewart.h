#pragma once
// Stewart platforms (6-6 in general): model, inverse kinematics and rates (Masory et al. 1A/3
// eq. 2; Masory, Wang & Zhuang 2C/2 eq. 1), constraint checks along motions (1A/3), and forward
// kinematics: Newton from a guess, all assemblies of the 3-3 (octahedral) platform through its
// degree-16 resultant in one half-angle (8 in x^2 for planar layouts; Griffis & Duffy 1A/2), and
// a documented multi-start for general 6-6 layouts.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "cairn/common/result.h"

namespace cairn::geometry {

/// Pose of the plate frame P in the base frame B: position p_BP and roll-pitch-yaw with
/// R_BP = Rz(yaw) * Ry(pitch) * Rx(roll).
struct PlatformPose {
  Eigen::Vector3d p_BP = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
};

struct StewartPlatform {
  std::string name;
  std::array<Eigen::Vector3d, 6> p_BBi;  // base joint centres in B
  std::array<Eigen::Vector3d, 6> p_PPi;  // plate joint centres in P; leg i joins B_i to P_i
  double leg_min = 0, leg_max = 0;       // joint-centre to joint-centre [m]
  /// Joint axes (unit): base U-joint neutral axis in B, plate ball-joint neutral axis in P
  /// (pointing from the joint into the leg). Joint angle = angle between leg and this axis.
  std::array<Eigen::Vector3d, 6> base_axis_B, plate_axis_P;
  double base_joint_max = 0, plate_joint_max = 0;  // [rad]
  double leg_diameter = 0;                         // [m]
  double interference_clearance = 0;               // extra gap required between legs [m]
  PlatformPose home;
};

/// 1A/3: R_b = 3 ft, R_p = 1 ft, base angles 30..330 deg, plate 15..345 deg, legs 54 in with
/// 30 in stroke, home [0, 0, 5.85 ft, 0, 0, 0] at mid-stroke (see docs/stewart.md for the
/// pairing and the joint-plane offset that make the published numbers consistent).
StewartPlatform SpaceEmulatorPlatform();
/// 2C/2: same layout scaled to legs of 4.5-7.5 ft.
StewartPlatform CalibrationStudyPlatform();
std::optional<StewartPlatform> PlatformPreset(const std::string& name);

Eigen::Matrix3d RotationFromRpy(const Eigen::Vector3d& rpy);
/// The pose with position `p` and roll-pitch-yaw `rpy` (RotationFromRpy).
Eigen::Isometry3d PoseFromRpy(const Eigen::Vector3d& p, const Eigen::Vector3d& rpy);
Eigen::Vector3d RpyFromRotation(const Eigen::Matrix3d& R);
/// omega_B = RpyRateMatrix(rpy) * d(rpy)/dt.
Eigen::Matrix3d RpyRateMatrix(const Eigen::Vector3d& rpy);

/// Returns an error message if the layout is unusable (non-finite, degenerate, bad limits).
Status ValidatePlatform(const StewartPlatform& platform);
Status ValidatePose(const PlatformPose& pose);

using LegVector = Eigen::Matrix<double, 6, 1>;

/// L_i = |R p_i + q - b_i| (1A/3 eq. 2).
LegVector LegLengths(const StewartPlatform& platform, const PlatformPose& pose);

/// Inverse Jacobian: leg rates = J * [v_BP; omega_B] (rows [n_i^T, (R p_i x n_i)^T]).
Eigen::Matrix<double, 6, 6> PlatformJacobian(const StewartPlatform& platform,
                                             const PlatformPose& pose);
/// d L / d [position; rpy].
Eigen::Matrix<double, 6, 6> LegLengthJacobianRpy(const StewartPlatform& platform,
                                                 const PlatformPose& pose);

struct ConstraintViolation {
  std::string constraint;  // leg_length | base_joint_angle | plate_joint_angle | leg_interference
  std::vector<int> legs;
  double margin = 0;  // < 0: by how much (metres or radians)
  double time = 0;    // for trajectories
};

/// All constraint margins at a pose (the minimum per constraint and leg/pair).
struct ConstraintMargins {
  LegVector leg_lengths;
  std::array<double, 6> length_margin;  // min(L - Lmin, Lmax - L)
  std::array<double, 6> base_angle_margin, plate_angle_margin;
  std::array<std::array<double, 6>, 6> pair_margin;  // distance - (diameter + clearance), i < j
};
ConstraintMargins ComputeMargins(const StewartPlatform& platform, const PlatformPose& pose);
std::vector<ConstraintViolation> CheckPose(const StewartPlatform& platform,
                                           const PlatformPose& pose);

/// A straight line in pose space from `from` to `to` with a trapezoidal velocity profile
/// (accelerate for accel_time, cruise, decelerate), lasting `duration`; or a list of poses
/// at `period` spacing (linear in between).
struct PlatformTrajectory {
  PlatformPose from, to;
  double duration = 1.0, accel_time = 0.25;
  std::vector<PlatformPose> poses;  // if non-empty, used instead of from/to
  double period = 0.05;             // control period (1A/3: 50 ms)
};
Status ValidateTrajectory(const PlatformTrajectory& trajectory);
PlatformPose TrajectoryPose(const PlatformTrajectory& trajectory, double t);
double TrajectoryDuration(const PlatformTrajectory& trajectory);

struct TrajectoryCheck {
  bool feasible = true;
  std::vector<ConstraintViolation> violations;  // at the first violating time
  int samples = 0;      // control-period samples checked
  int subdivisions = 0; // extra evaluations between samples
};
/// Checks every control-period sample and, between samples, uses Lipschitz bounds on each margin
/// (leg speed <= |v| + |omega| |p_i|) to prove the interval safe or bisect it; a violation between
/// samples cannot be missed (to `time_resolution`).
TrajectoryCheck CheckTrajectory(const StewartPlatform& platform,
                                const PlatformTrajectory& trajectory,
                                double time_resolution = 1e-4);

struct ForwardSolution {
  PlatformPose pose;
  double residual = 0;  // max |L_i(pose) - L_i|
  int iterations = 0;
};
/// Damped Newton from `initial` (the nearest assembly); nullopt if it does not converge within
/// `max_iterations`.
std::optional<ForwardSolution> ForwardNewton(const StewartPlatform& platform,
                                             const LegVector& legs, const PlatformPose& initial,
                                             int max_iterations = 50);

/// True if the layout is octahedral (3 distinct base and 3 distinct plate points, legs forming
/// one 6-cycle), where the closed form applies.
bool IsOctahedral(const StewartPlatform& platform);
/// True for the special 6-6 of Griffis & Duffy (1A/2): three vertices per side, every leg from a
/// vertex of one triangle to a point on an edge line of the other, in the octahedral cycle. Its
/// forward kinematics reduces exactly to an equivalent octahedron (Stewart's theorem).
bool IsSpecialSixSix(const StewartPlatform& platform);

/// All real assemblies. Octahedral and special 6-6: closed form (resultant polynomial + back
/// substitution, each polished by Newton). Otherwise: seeded multi-start Newton (`starts` starts), deduplicated.
/// Every returned pose satisfies the leg lengths to 1e-9 m. Sorted by distance to `reference`.
std::vector<ForwardSolution> ForwardAll(const StewartPlatform& platform, const LegVector& legs,
                                        const PlatformPose& reference, int starts = 400);
/// The multi-start alone (seeded; any layout). Not guaranteed complete: it finds the assemblies
/// whose basins the starts hit.
std::vector<ForwardSolution> ForwardMultiStart(const StewartPlatform& platform,
                                               const LegVector& legs,
                                               const PlatformPose& reference, int starts);

}  // namespace cairn::geometry
