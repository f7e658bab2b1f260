#include "cairn/planning/moving_obstacles.h"

#include <algorithm>
#include <cmath>

namespace cairn::planning {

Status ValidateMovingObstacle(const MovingObstacle& m, int i) {
  const std::string name = "moving_obstacles[" + std::to_string(i) + "]";
  if (!std::isfinite(m.t) || !m.position.allFinite() || !m.velocity.allFinite() || !std::isfinite(m.curvature))
    return Error{name + " has non-finite values"};
  if (!(m.radius > 0) || !(m.radius <= 1000))
    return Error{name + ".radius must be in (0, 1000] m, got " + geometry::FullPrecision(m.radius)};
  if (m.position.cwiseAbs().maxCoeff() > 1e7) return Error{name + ".position lies beyond 1e7 m"};
  if (m.velocity.norm() > 1000) return Error{name + " moves faster than 1000 m/s"};
  return Status();
}

Eigen::Vector3d PredictMovingObstacle(const MovingObstacle& m, double tau) {
  const double speed = m.velocity.head<2>().norm();
  const double th = std::atan2(m.velocity.y(), m.velocity.x()), k = m.curvature, len = speed * tau;
  Eigen::Vector3d p = m.position;
  if (std::abs(k) < 1e-12 || speed == 0) {
    p.head<2>() += m.velocity.head<2>() * tau;
  } else {
    p.x() += (std::sin(th + k * len) - std::sin(th)) / k;
    p.y() += (std::cos(th) - std::cos(th + k * len)) / k;
  }
  p.z() += m.velocity.z() * tau;
  return p;
}

namespace {

// Andrew's monotone chain; counter-clockwise, no repeated end point.
geometry::Ring ConvexHull(std::vector<geometry::Vec2> pts) {
  std::sort(pts.begin(), pts.end(), [](auto a, auto b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  auto cross = [](geometry::Vec2 o, geometry::Vec2 a, geometry::Vec2 b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
  };
  geometry::Ring hull(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i - 1]) <= 0) --k;
    hull[k++] = pts[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

}  // namespace

std::vector<geometry::Ring> FootprintPolygons(const MovingObstacle& m, double horizon, double dt, int sides) {
  std::vector<geometry::Ring> out;
  const double speed = m.velocity.head<2>().norm();
  if (speed > 0) dt = std::min(dt, 1.5 * m.radius / speed);
  const int steps = speed > 0 ? std::min(2000, std::max(1, static_cast<int>(std::ceil(horizon / dt)))) : 0;
  // Between two samples the centre runs on an arc; its chord is off by the sagitta at most.
  const double chord = speed * dt, sagitta = std::abs(m.curvature) * chord * chord / 8;
  const double R = (m.radius + sagitta) / std::cos(M_PI / sides);  // circumscribes the disc
  auto polygon_at = [&](double tau, std::vector<geometry::Vec2>* pts) {
    const Eigen::Vector3d c = PredictMovingObstacle(m, tau);
    for (int s = 0; s < sides; ++s) {
      const double a = 2 * M_PI * s / sides;
      pts->push_back({c.x() + R * std::cos(a), c.y() + R * std::sin(a)});
    }
  };
  if (steps == 0) {  // standing still: one polygon
    std::vector<geometry::Vec2> pts;
    polygon_at(0, &pts);
    out.push_back(ConvexHull(pts));
    return out;
  }
  // One convex hull per pair of consecutive positions: it contains every disc in between.
  for (int k = 0; k < steps; ++k) {
    std::vector<geometry::Vec2> pts;
    polygon_at(std::min(horizon, k * dt), &pts);
    polygon_at(std::min(horizon, (k + 1) * dt), &pts);
    out.push_back(ConvexHull(pts));
  }
  return out;
}

}  // namespace cairn::planning
