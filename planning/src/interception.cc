#include "cairn/planning/interception.h"

#include <cmath>

namespace cairn::planning {

Interception EarliestInterception(const std::function<Eigen::Vector3d(double)>& object_at,
                                  const Eigen::Vector3d& robot, double max_speed, double horizon,
                                  double dt) {
  Interception out;
  if (!(max_speed > 0) || !(horizon >= 0) || !(dt > 0) || !robot.allFinite()) return out;
  auto gap = [&](double t) { return (object_at(t) - robot).norm() - max_speed * t; };
  if (gap(0) <= 0) {
    out = {true, 0.0, object_at(0), 0.0};
    return out;
  }
  double lo = 0;
  for (double t = dt; t <= horizon + 1e-12; t += dt) {
    if (gap(t) <= 0) {
      double hi = t;
      while (hi - lo > 1e-6) {
        const double mid = 0.5 * (lo + hi);
        (gap(mid) <= 0 ? hi : lo) = mid;
      }
      out.found = true;
      out.time = hi;
      out.point = object_at(hi);
      out.robot_speed = (out.point - robot).norm() / hi;
      return out;
    }
    lo = t;
  }
  return out;
}

}  // namespace cairn::planning
