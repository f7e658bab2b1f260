#include "cairn/perception/ultrasonic_ring.h"

#include <cmath>
#include <limits>

namespace cairn::perception {
namespace {

// Distance along the unit ray (o, d) to the first intersection with the disc, or +inf.
double RayDisc(Vec2 o, Vec2 d, const Disc& disc) {
  const Vec2 m = o - disc.center;
  const double b = geometry::Dot(m, d);
  const double c = geometry::Dot(m, m) - disc.radius * disc.radius;
  if (c <= 0.0) return 0.0;  // sensor inside the obstacle
  const double disc2 = b * b - c;
  if (disc2 < 0.0 || b > 0.0) return std::numeric_limits<double>::infinity();
  return -b - std::sqrt(disc2);
}

}  // namespace

std::vector<UltrasonicReading> SimulateRing(Vec2 p_WV, double yaw_WV,
                                            const UltrasonicRingParams& params,
                                            const std::vector<Disc>& obstacles) {
  std::vector<UltrasonicReading> readings;
  readings.reserve(params.count);
  for (int i = 0; i < params.count; ++i) {
    const double bearing = yaw_WV + 2.0 * M_PI * i / params.count;
    const Vec2 axis{std::cos(bearing), std::sin(bearing)};
    const Vec2 p_WS = p_WV + params.mount_radius * axis;
    double best = params.max_range;
    for (int r = 0; r < params.rays_per_beam; ++r) {
      const double frac = params.rays_per_beam > 1 ? double(r) / (params.rays_per_beam - 1) : 0.5;
      const double a = bearing + (frac - 0.5) * params.beam_width;
      const Vec2 d{std::cos(a), std::sin(a)};
      for (const Disc& disc : obstacles) best = std::min(best, RayDisc(p_WS, d, disc));
    }
    readings.push_back({p_WS, bearing, best});
  }
  return readings;
}

geometry::Ring EchoRegion(const UltrasonicReading& reading, const UltrasonicRingParams& params,
                          double thickness) {
  geometry::Ring ring;
  constexpr int kArc = 4;
  for (int k = 0; k <= kArc; ++k) {
    const double a = reading.bearing_W + (double(k) / kArc - 0.5) * params.beam_width;
    ring.push_back(reading.p_WS + reading.range * Vec2{std::cos(a), std::sin(a)});
  }
  // Outer arc, circumscribed so that it contains the true annulus.
  const double outer = (reading.range + thickness) / std::cos(params.beam_width / (2 * kArc));
  for (int k = kArc; k >= 0; --k) {
    const double a = reading.bearing_W + (double(k) / kArc - 0.5) * params.beam_width;
    ring.push_back(reading.p_WS + outer * Vec2{std::cos(a), std::sin(a)});
  }
  return ring;
}

}  // namespace cairn::perception
