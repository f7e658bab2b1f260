// Stewart platform model, inverse kinematics and rates (Masory et al. 1A/3 eq. 2).
#include <Eigen/Geometry>
#include <cmath>

#include "cairn/geometry/polygon.h"  // FullPrecision
#include "cairn/geometry/stewart.h"

namespace cairn::geometry {
namespace {

constexpr double kFt = 0.3048, kIn = 0.0254;
constexpr double kDeg = M_PI / 180.0;

std::string Vec3Text(const Eigen::Vector3d& v) {
  return "(" + FullPrecision(v.x()) + ", " + FullPrecision(v.y()) + ", " + FullPrecision(v.z()) +
         ")";
}

// The 1A/3 layout. Leg i joins base angle 30 + 60 i to the plate point 15 deg away from it
// (15/105/135/225/255/345 in the published order) so every leg has the same horizontal run,
// sqrt(Rb^2 + Rp^2 - 2 Rb Rp cos 15deg). With legs of 54-84 in the published home height of
// 5.85 ft cannot be mid-stroke if {P} sits in the joint plane (70.2 in > 69 in); the plate frame
// is therefore placed `plate_offset` above the ball-joint centres so that the home pose drives
// every leg to exactly 1/2 (Lmin + Lmax), as the paper states.
StewartPlatform SixSixLayout(const std::string& name, double rb, double rp, double leg_min,
                             double leg_max, double home_z) {
  StewartPlatform p;
  p.name = name;
  const double base_deg[6] = {30, 90, 150, 210, 270, 330};
  const double plate_deg[6] = {15, 105, 135, 225, 255, 345};
  const double run = std::sqrt(rb * rb + rp * rp - 2 * rb * rp * std::cos(15 * kDeg));
  const double mid = 0.5 * (leg_min + leg_max);
  const double rise = std::sqrt(mid * mid - run * run);
  const double plate_offset = home_z - rise;
  for (int i = 0; i < 6; ++i) {
    p.p_BBi[i] = {rb * std::cos(base_deg[i] * kDeg), rb * std::sin(base_deg[i] * kDeg), 0.0};
    p.p_PPi[i] = {rp * std::cos(plate_deg[i] * kDeg), rp * std::sin(plate_deg[i] * kDeg),
                  -plate_offset};
    p.base_axis_B[i] = Eigen::Vector3d::UnitZ();
    p.plate_axis_P[i] = -Eigen::Vector3d::UnitZ();
  }
  p.leg_min = leg_min;
  p.leg_max = leg_max;
  // Not published (1A/3 cites [9]); typical hydraulic-platform U-joints and ball joints.
  p.base_joint_max = 40 * kDeg;
  p.plate_joint_max = 40 * kDeg;
  p.leg_diameter = 2.5 * kIn;  // 1.5 in bore cylinder body
  p.interference_clearance = 0.01;
  p.home.p_BP = {0, 0, home_z};
  return p;
}

}  // namespace

StewartPlatform SpaceEmulatorPlatform() {
  return SixSixLayout("space_emulator", 3 * kFt, 1 * kFt, 54 * kIn, 84 * kIn, 5.85 * kFt);
}

StewartPlatform CalibrationStudyPlatform() {
  // 2C/2 section 5: Rb = 3 ft, Rp = 1 ft, legs 4.5-7.5 ft; home at mid-stroke in the joint plane.
  const double run = std::sqrt(9.0 + 1.0 - 6.0 * std::cos(15 * kDeg)) * kFt;
  const double mid = 6.0 * kFt;
  return SixSixLayout("calibration_study", 3 * kFt, 1 * kFt, 4.5 * kFt, 7.5 * kFt,
                      std::sqrt(mid * mid - run * run));
}

std::optional<StewartPlatform> PlatformPreset(const std::string& name) {
  if (name == "space_emulator") return SpaceEmulatorPlatform();
  if (name == "calibration_study") return CalibrationStudyPlatform();
  return std::nullopt;
}

Eigen::Matrix3d RotationFromRpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Isometry3d PoseFromRpy(const Eigen::Vector3d& p, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = p;
  X.linear() = RotationFromRpy(rpy);
  return X;
}

Eigen::Vector3d RpyFromRotation(const Eigen::Matrix3d& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return {roll, pitch, yaw};
}

Eigen::Matrix3d RpyRateMatrix(const Eigen::Vector3d& rpy) {
  // omega = yaw_dot z + pitch_dot Rz(yaw) y + roll_dot Rz(yaw) Ry(pitch) x.
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d Ry = Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()).toRotationMatrix();
  Eigen::Matrix3d E;
  E.col(0) = Rz * Ry * Eigen::Vector3d::UnitX();
  E.col(1) = Rz * Eigen::Vector3d::UnitY();
  E.col(2) = Eigen::Vector3d::UnitZ();
  return E;
}

Status ValidatePose(const PlatformPose& pose) {
  if (!pose.p_BP.allFinite() || !pose.rpy.allFinite())
    return Error{"pose is not finite: position " + Vec3Text(pose.p_BP) + ", rpy " + Vec3Text(pose.rpy)};
  return Status();
}

Status ValidatePlatform(const StewartPlatform& p) {
  for (int i = 0; i < 6; ++i) {
    if (!p.p_BBi[i].allFinite() || !p.p_PPi[i].allFinite())
      return Error{"joint centre of leg " + std::to_string(i) + " is not finite"};
    if (!p.base_axis_B[i].allFinite() || !p.plate_axis_P[i].allFinite() ||
        p.base_axis_B[i].norm() < 1e-9 || p.plate_axis_P[i].norm() < 1e-9)
      return Error{"joint axis of leg " + std::to_string(i) + " is not a finite non-zero vector"};
  }
  if (!(std::isfinite(p.leg_min) && std::isfinite(p.leg_max) && p.leg_min > 0 &&
        p.leg_max > p.leg_min))
    return Error{"leg range must satisfy 0 < leg_min < leg_max, got [" + FullPrecision(p.leg_min) +
           ", " + FullPrecision(p.leg_max) + "]"};
  if (!(p.base_joint_max > 0 && p.base_joint_max <= M_PI && p.plate_joint_max > 0 &&
        p.plate_joint_max <= M_PI))
    return Error{"joint angle limits must be in (0, pi]"};
  if (!(std::isfinite(p.leg_diameter) && p.leg_diameter >= 0 &&
        std::isfinite(p.interference_clearance) && p.interference_clearance >= 0))
    return Error{"leg_diameter and interference_clearance must be finite and >= 0"};
  // Degenerate layouts: the base (and plate) joint centres must span a plane, else the platform
  // is singular everywhere (e.g. all joints collinear).
  auto spans_plane = [](const std::array<Eigen::Vector3d, 6>& pts) {
    for (int a = 0; a < 6; ++a)
      for (int b = a + 1; b < 6; ++b)
        for (int c = b + 1; c < 6; ++c)
          if ((pts[b] - pts[a]).cross(pts[c] - pts[a]).norm() > 1e-9) return true;
    return false;
  };
  if (!spans_plane(p.p_BBi)) return Error{"degenerate layout: the base joint centres are collinear"};
  if (!spans_plane(p.p_PPi)) return Error{"degenerate layout: the plate joint centres are collinear"};
  return Status();
}

LegVector LegLengths(const StewartPlatform& p, const PlatformPose& pose) {
  const Eigen::Matrix3d R = RotationFromRpy(pose.rpy);
  LegVector L;
  for (int i = 0; i < 6; ++i) L[i] = (R * p.p_PPi[i] + pose.p_BP - p.p_BBi[i]).norm();
  return L;
}

Eigen::Matrix<double, 6, 6> PlatformJacobian(const StewartPlatform& p, const PlatformPose& pose) {
  const Eigen::Matrix3d R = RotationFromRpy(pose.rpy);
  Eigen::Matrix<double, 6, 6> J;
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d r = R * p.p_PPi[i];
    const Eigen::Vector3d l = r + pose.p_BP - p.p_BBi[i];
    const Eigen::Vector3d n = l / l.norm();
    J.row(i).head<3>() = n.transpose();
    J.row(i).tail<3>() = r.cross(n).transpose();
  }
  return J;
}

Eigen::Matrix<double, 6, 6> LegLengthJacobianRpy(const StewartPlatform& p,
                                                 const PlatformPose& pose) {
  Eigen::Matrix<double, 6, 6> J = PlatformJacobian(p, pose);
  J.rightCols<3>() = J.rightCols<3>() * RpyRateMatrix(pose.rpy);
  return J;
}

}  // namespace cairn::geometry
