#include "cairn/planning/path_follower.h"

#include <algorithm>
#include <cmath>

namespace cairn::planning {
namespace {
double WrapAngle(double a) { return std::remainder(a, 2.0 * M_PI); }
}  // namespace

VehicleState StepVehicle(const VehicleState& s, double steer, double target_speed,
                         const VehicleParams& p, double dt) {
  VehicleState out = s;
  steer = std::clamp(steer, -p.max_steer, p.max_steer);
  const double dv = target_speed - s.speed;
  out.speed = s.speed + std::clamp(dv, -p.max_brake * dt, p.max_accel * dt);
  out.speed = std::max(0.0, out.speed);
  const double v = 0.5 * (s.speed + out.speed);
  out.yaw_WV = WrapAngle(s.yaw_WV + v / p.wheelbase * std::tan(steer) * dt);
  const double mid_yaw = s.yaw_WV + 0.5 * WrapAngle(out.yaw_WV - s.yaw_WV);
  out.p_WV = s.p_WV + Vec2{v * dt * std::cos(mid_yaw), v * dt * std::sin(mid_yaw)};
  return out;
}

CarrotFollower::CarrotFollower(VehicleParams vehicle, CarrotParams carrot)
    : vehicle_(vehicle), carrot_(carrot) {}

void CarrotFollower::SetPath(std::vector<Vec2> path) {
  path_ = std::move(path);
  cumulative_.assign(path_.size(), 0.0);
  for (size_t i = 1; i < path_.size(); ++i)
    cumulative_[i] = cumulative_[i - 1] + geometry::Distance(path_[i - 1], path_[i]);
  length_ = cumulative_.empty() ? 0.0 : cumulative_.back();
  carrot_s_ = 0.0;
  integral_ = 0.0;
  has_last_error_ = false;
}

Vec2 CarrotFollower::PointAt(double s) const {
  if (path_.empty()) return {};
  s = std::clamp(s, 0.0, length_);
  const size_t k = std::upper_bound(cumulative_.begin(), cumulative_.end(), s) - cumulative_.begin();
  if (k >= path_.size()) return path_.back();
  const size_t i = k - 1;
  const double seg = cumulative_[k] - cumulative_[i];
  const double t = seg > 0 ? (s - cumulative_[i]) / seg : 0.0;
  return path_[i] + t * (path_[k] - path_[i]);
}

std::vector<Vec2> CarrotFollower::RemainingPath() const {
  std::vector<Vec2> out;
  if (path_.empty()) return out;
  out.push_back(PointAt(carrot_s_));
  for (size_t i = 0; i < path_.size(); ++i)
    if (cumulative_[i] > carrot_s_) out.push_back(path_[i]);
  return out;
}

FollowerCommand CarrotFollower::Update(const VehicleState& state, double dt) {
  FollowerCommand cmd;
  if (path_.size() < 2) {
    cmd.done = true;
    return cmd;
  }
  const Vec2 goal = path_.back();
  if (geometry::Distance(state.p_WV, goal) < carrot_.goal_tolerance) {
    cmd.done = true;
    cmd.carrot = goal;
    return cmd;
  }
  // Move the carrot ahead while the vehicle is within reach of it.
  while (carrot_s_ < length_ &&
         geometry::Distance(state.p_WV, PointAt(carrot_s_)) < carrot_.carrot_reach) {
    carrot_s_ = std::min(length_, carrot_s_ + carrot_.carrot_step);
  }
  cmd.carrot = PointAt(carrot_s_);
  const Vec2 to_carrot = cmd.carrot - state.p_WV;
  const double desired_azimuth = std::atan2(to_carrot.y, to_carrot.x);
  const double error = WrapAngle(desired_azimuth - state.yaw_WV);
  integral_ = std::clamp(integral_ + error * dt, -1.0, 1.0);
  const double derivative = has_last_error_ && dt > 0 ? WrapAngle(error - last_error_) / dt : 0.0;
  last_error_ = error;
  has_last_error_ = true;
  cmd.steer = std::clamp(carrot_.kp * error + carrot_.ki * integral_ + carrot_.kd * derivative,
                         -vehicle_.max_steer, vehicle_.max_steer);

  // 1D/3 curvature speed limit: lateral acceleration v^2 / R <= a_max with R = L / tan|steer|.
  double v = vehicle_.max_speed;
  const double curvature = std::abs(std::tan(cmd.steer)) / vehicle_.wheelbase;
  if (curvature > 1e-9) v = std::min(v, std::sqrt(vehicle_.max_lateral_accel / curvature));
  // Large heading errors: turn almost in place rather than sweep wide.
  if (std::abs(error) > M_PI / 3) v = std::min(v, 0.4);
  // Brake to stop at the goal.
  const double to_goal = geometry::Distance(state.p_WV, goal);
  v = std::min(v, std::sqrt(2.0 * 0.5 * vehicle_.max_brake * to_goal));
  cmd.target_speed = std::max(v, 0.05);
  return cmd;
}

}  // namespace cairn::planning
