// Constraint checks of Masory et al. 1A/3 ("1) link length limitations; 2) joint angle
// limitations; and 3) links interference"), at a pose and along a motion.
#include <fcl/narrowphase/detail/primitive_shape_algorithm/capsule_capsule.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>

#include "cairn/geometry/polygon.h"
#include "cairn/geometry/stewart.h"

namespace cairn::geometry {
namespace {

// Leg i as an FCL capsule: canonical frame centred on the segment, z along it.
fcl::Transform3d CapsuleFrame(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  fcl::Transform3d X = fcl::Transform3d::Identity();
  X.translation() = 0.5 * (a + b);
  X.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), b - a)
                   .toRotationMatrix();
  return X;
}

double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace

ConstraintMargins ComputeMargins(const StewartPlatform& p, const PlatformPose& pose) {
  ConstraintMargins m;
  const Eigen::Matrix3d R = RotationFromRpy(pose.rpy);
  std::array<Eigen::Vector3d, 6> top;
  for (int i = 0; i < 6; ++i) {
    top[i] = R * p.p_PPi[i] + pose.p_BP;
    const Eigen::Vector3d leg = top[i] - p.p_BBi[i];
    const double L = leg.norm();
    m.leg_lengths[i] = L;
    m.length_margin[i] = std::min(L - p.leg_min, p.leg_max - L);
    m.base_angle_margin[i] = p.base_joint_max - AngleBetween(leg, p.base_axis_B[i]);
    m.plate_angle_margin[i] = p.plate_joint_max - AngleBetween(-leg, R * p.plate_axis_P[i]);
  }
  const double radius = 0.5 * p.leg_diameter;
  for (int i = 0; i < 6; ++i) {
    m.pair_margin[i][i] = std::numeric_limits<double>::infinity();
    for (int j = i + 1; j < 6; ++j) {
      double distance = 0;
      const double len_i = m.leg_lengths[i], len_j = m.leg_lengths[j];
      if (len_i > 1e-12 && len_j > 1e-12) {
        const fcl::Capsuled ci(radius, len_i), cj(radius, len_j);
        fcl::Vector3d wi, wj;
        fcl::detail::capsuleCapsuleDistance(ci, CapsuleFrame(p.p_BBi[i], top[i]), cj,
                                            CapsuleFrame(p.p_BBi[j], top[j]), &distance, &wi,
                                            &wj);
      }
      // Legs that share a joint centre (3-3 layouts) meet by design there; only their bodies
      // away from the common joint can interfere, which the joint-angle limits already bound.
      const bool share_joint = (p.p_BBi[i] - p.p_BBi[j]).norm() < 1e-9 ||
                               (p.p_PPi[i] - p.p_PPi[j]).norm() < 1e-9;
      m.pair_margin[i][j] = m.pair_margin[j][i] =
          share_joint ? std::numeric_limits<double>::infinity()
                      : distance - p.interference_clearance;
    }
  }
  return m;
}

std::vector<ConstraintViolation> CheckPose(const StewartPlatform& p, const PlatformPose& pose) {
  const ConstraintMargins m = ComputeMargins(p, pose);
  std::vector<ConstraintViolation> out;
  for (int i = 0; i < 6; ++i)
    if (m.length_margin[i] < 0) out.push_back({"leg_length", {i}, m.length_margin[i], 0});
  for (int i = 0; i < 6; ++i)
    if (m.base_angle_margin[i] < 0)
      out.push_back({"base_joint_angle", {i}, m.base_angle_margin[i], 0});
  for (int i = 0; i < 6; ++i)
    if (m.plate_angle_margin[i] < 0)
      out.push_back({"plate_joint_angle", {i}, m.plate_angle_margin[i], 0});
  for (int i = 0; i < 6; ++i)
    for (int j = i + 1; j < 6; ++j)
      if (m.pair_margin[i][j] < 0) out.push_back({"leg_interference", {i, j}, m.pair_margin[i][j], 0});
  return out;
}

Status ValidateTrajectory(const PlatformTrajectory& t) {
  if (!(std::isfinite(t.period) && t.period > 0)) return Error{"trajectory period must be > 0"};
  if (!t.poses.empty()) {
    if (t.poses.size() > 1000000) return Error{"trajectory has more than 10^6 poses"};
    for (size_t k = 0; k < t.poses.size(); ++k)
      if (Status e = ValidatePose(t.poses[k]); !e.ok()) return Error{"trajectory pose " + std::to_string(k) + ": " + e.message()};
    return Status();
  }
  if (Status e = ValidatePose(t.from); !e.ok()) return Error{"trajectory from: " + e.message()};
  if (Status e = ValidatePose(t.to); !e.ok()) return Error{"trajectory to: " + e.message()};
  if (!(std::isfinite(t.duration) && t.duration > 0 && t.duration <= 1e5))
    return Error{"trajectory duration must be in (0, 1e5] s, got " + FullPrecision(t.duration)};
  if (!(std::isfinite(t.accel_time) && t.accel_time > 0 && 2 * t.accel_time <= t.duration))
    return Error{"trajectory accel_time must be in (0, duration/2], got " + FullPrecision(t.accel_time)};
  if (t.duration / t.period > 1e6) return Error{"trajectory has more than 10^6 control periods"};
  return Status();
}

double TrajectoryDuration(const PlatformTrajectory& t) {
  return t.poses.empty() ? t.duration : t.period * (std::max<size_t>(t.poses.size(), 1) - 1);
}

namespace {
// Trapezoidal profile s(t) in [0, 1] and its peak rate.
double ProfileS(const PlatformTrajectory& t, double time) {
  const double T = t.duration, ta = t.accel_time;
  const double vmax = 1.0 / (T - ta);  // area under the trapezoid = 1
  const double a = vmax / ta;
  time = std::clamp(time, 0.0, T);
  if (time < ta) return 0.5 * a * time * time;
  if (time <= T - ta) return 0.5 * a * ta * ta + vmax * (time - ta);
  const double r = T - time;
  return 1.0 - 0.5 * a * r * r;
}
double ProfileMaxRate(const PlatformTrajectory& t) { return 1.0 / (t.duration - t.accel_time); }

PlatformPose Lerp(const PlatformPose& a, const PlatformPose& b, double s) {
  return {a.p_BP + s * (b.p_BP - a.p_BP), a.rpy + s * (b.rpy - a.rpy)};
}
}  // namespace

PlatformPose TrajectoryPose(const PlatformTrajectory& t, double time) {
  if (t.poses.empty()) return Lerp(t.from, t.to, ProfileS(t, time));
  if (t.poses.size() == 1) return t.poses[0];
  const double u = std::clamp(time / t.period, 0.0, double(t.poses.size() - 1));
  const size_t k = std::min(static_cast<size_t>(u), t.poses.size() - 2);
  return Lerp(t.poses[k], t.poses[k + 1], u - k);
}

TrajectoryCheck CheckTrajectory(const StewartPlatform& p, const PlatformTrajectory& t,
                                double time_resolution) {
  TrajectoryCheck result;
  const double T = TrajectoryDuration(t);
  // Pose-space speed bounds on an interval: |v| and |omega| <= |rpy_dot|_1 (omega is a sum of
  // unit axes times the rpy rates).
  auto rates = [&](double t0, double t1, double* v, double* w) {
    if (t.poses.empty()) {
      const double s_dot = ProfileMaxRate(t);
      *v = s_dot * (t.to.p_BP - t.from.p_BP).norm();
      *w = s_dot * (t.to.rpy - t.from.rpy).lpNorm<1>();
      return;
    }
    *v = *w = 0;
    const size_t k0 = static_cast<size_t>(std::floor(t0 / t.period));
    const size_t k1 = std::min(static_cast<size_t>(std::ceil(t1 / t.period)), t.poses.size() - 1);
    for (size_t k = k0; k < k1; ++k) {
      *v = std::max(*v, (t.poses[k + 1].p_BP - t.poses[k].p_BP).norm() / t.period);
      *w = std::max(*w, (t.poses[k + 1].rpy - t.poses[k].rpy).lpNorm<1>() / t.period);
    }
  };
  std::array<double, 6> plate_radius;
  for (int i = 0; i < 6; ++i) plate_radius[i] = p.p_PPi[i].norm();

  // Smallest value of each margin over [t0, t1] is >= (m0 + m1 - K (t1 - t0)) / 2 for a
  // K-Lipschitz margin. Returns true if every constraint is proven satisfied on the interval.
  auto proven_safe = [&](const ConstraintMargins& a, const ConstraintMargins& b, double t0,
                         double t1) {
    double v, w;
    rates(t0, t1, &v, &w);
    const double dt = t1 - t0;
    for (int i = 0; i < 6; ++i) {
      const double speed = v + w * plate_radius[i];  // joint P_i speed bounds |dL_i/dt|
      if (a.length_margin[i] + b.length_margin[i] - speed * dt < 0) return false;
      // |d(unit leg)/dt| <= |dl/dt| / L; the plate axis also turns at |omega|.
      const double shortest = std::max(1e-6, std::min(a.leg_lengths[i], b.leg_lengths[i]) - speed * dt);
      const double turn = speed / shortest;
      if (a.base_angle_margin[i] + b.base_angle_margin[i] - turn * dt < 0) return false;
      if (a.plate_angle_margin[i] + b.plate_angle_margin[i] - (turn + w) * dt < 0) return false;
      for (int j = i + 1; j < 6; ++j) {
        if (std::isinf(a.pair_margin[i][j])) continue;
        // Segment distance is 1-Lipschitz in each end point.
        const double k = speed + v + w * plate_radius[j];
        if (a.pair_margin[i][j] + b.pair_margin[i][j] - k * dt < 0) return false;
      }
    }
    return true;
  };

  auto any_negative = [](const ConstraintMargins& m) {
    for (int i = 0; i < 6; ++i) {
      if (m.length_margin[i] < 0 || m.base_angle_margin[i] < 0 || m.plate_angle_margin[i] < 0)
        return true;
      for (int j = i + 1; j < 6; ++j)
        if (m.pair_margin[i][j] < 0) return true;
    }
    return false;
  };
  // Earliest violating time in (t0, t1], given margins a at t0 (safe) and b at t1; -1 if none.
  // Left half first, so the first hit is the earliest (to time_resolution).
  std::function<double(double, double, const ConstraintMargins&, const ConstraintMargins&)>
      first_violation = [&](double t0, double t1, const ConstraintMargins& a,
                            const ConstraintMargins& b) -> double {
    if (proven_safe(a, b, t0, t1)) return -1.0;
    if (t1 - t0 <= time_resolution) return any_negative(b) ? t1 : -1.0;
    const double mid = 0.5 * (t0 + t1);
    ++result.subdivisions;
    const ConstraintMargins m = ComputeMargins(p, TrajectoryPose(t, mid));
    const double left = first_violation(t0, mid, a, m);
    if (left >= 0) return left;
    if (any_negative(m)) return mid;
    return first_violation(mid, t1, m, b);
  };
  auto report = [&](double time) {
    result.feasible = false;
    result.violations = CheckPose(p, TrajectoryPose(t, time));
    for (auto& x : result.violations) x.time = time;
  };

  const int steps = std::max(1, static_cast<int>(std::ceil(T / t.period - 1e-9)));
  ConstraintMargins prev = ComputeMargins(p, TrajectoryPose(t, 0.0));
  result.samples = 1;
  if (any_negative(prev)) {
    report(0.0);
    return result;
  }
  for (int k = 1; k <= steps; ++k) {
    const double t0 = (k - 1) * T / steps, t1 = k * T / steps;
    ++result.samples;
    const ConstraintMargins next = ComputeMargins(p, TrajectoryPose(t, t1));
    const double hit = first_violation(t0, t1, prev, next);
    if (hit >= 0) {
      report(hit);
      return result;
    }
    prev = next;
  }
  return result;
}

}  // namespace cairn::geometry
