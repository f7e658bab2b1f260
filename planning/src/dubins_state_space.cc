#include "cairn/planning/detail/dubins_state_space.h"

#include <algorithm>
#include <cmath>

namespace cairn::planning::detail {
namespace {

namespace ob = ompl::base;
using Path = ob::DubinsStateSpace::DubinsPath;

constexpr double kEps = 1e-6, kZero = -1e-7, kTwoPi = 2 * M_PI;

// OMPL 1.5.2's mod2pi, snapping included (the words below must agree with OMPL's own).
double Mod2Pi(double x) {
  if (x < 0 && x > kZero) return 0;
  double xm = x - kTwoPi * std::floor(x / kTwoPi);
  if (kTwoPi - xm < .5 * kEps) xm = 0.;
  return xm;
}

const ob::DubinsStateSpace::DubinsPathSegmentType* Type(int k) { return ob::DubinsStateSpace::dubinsPathType[k]; }

// The six words for a normalised problem (distance d in turning radii, headings alpha, beta
// relative to the line from start to goal): OMPL 1.5.2's formulas without their asserts.
Path Lsl(double d, double alpha, double beta) {
  const double ca = std::cos(alpha), sa = std::sin(alpha), cb = std::cos(beta), sb = std::sin(beta);
  const double tmp = 2. + d * d - 2. * (ca * cb + sa * sb - d * (sa - sb));
  if (tmp < kZero) return {};
  const double theta = std::atan2(cb - ca, d + sa - sb);
  return Path(Type(0), Mod2Pi(-alpha + theta), std::sqrt(std::max(tmp, 0.)), Mod2Pi(beta - theta));
}
Path Rsr(double d, double alpha, double beta) {
  const double ca = std::cos(alpha), sa = std::sin(alpha), cb = std::cos(beta), sb = std::sin(beta);
  const double tmp = 2. + d * d - 2. * (ca * cb + sa * sb - d * (sb - sa));
  if (tmp < kZero) return {};
  const double theta = std::atan2(ca - cb, d - sa + sb);
  return Path(Type(1), Mod2Pi(alpha - theta), std::sqrt(std::max(tmp, 0.)), Mod2Pi(-beta + theta));
}
Path Rsl(double d, double alpha, double beta) {
  const double ca = std::cos(alpha), sa = std::sin(alpha), cb = std::cos(beta), sb = std::sin(beta);
  const double tmp = d * d - 2. + 2. * (ca * cb + sa * sb - d * (sa + sb));
  if (tmp < kZero) return {};
  const double p = std::sqrt(std::max(tmp, 0.));
  const double theta = std::atan2(ca + cb, d - sa - sb) - std::atan2(2., p);
  return Path(Type(2), Mod2Pi(alpha - theta), p, Mod2Pi(beta - theta));
}
Path Lsr(double d, double alpha, double beta) {
  const double ca = std::cos(alpha), sa = std::sin(alpha), cb = std::cos(beta), sb = std::sin(beta);
  const double tmp = -2. + d * d + 2. * (ca * cb + sa * sb + d * (sa + sb));
  if (tmp < kZero) return {};
  const double p = std::sqrt(std::max(tmp, 0.));
  const double theta = std::atan2(-ca - cb, d + sa + sb) - std::atan2(-2., p);
  return Path(Type(3), Mod2Pi(-alpha + theta), p, Mod2Pi(-beta + theta));
}
Path Rlr(double d, double alpha, double beta) {
  const double ca = std::cos(alpha), sa = std::sin(alpha), cb = std::cos(beta), sb = std::sin(beta);
  const double tmp = .125 * (6. - d * d + 2. * (ca * cb + sa * sb + d * (sa - sb)));
  if (!(std::fabs(tmp) < 1.)) return {};
  const double p = kTwoPi - std::acos(tmp);
  const double theta = std::atan2(ca - cb, d - sa + sb);
  const double t = Mod2Pi(alpha - theta + .5 * p);
  return Path(Type(4), t, p, Mod2Pi(alpha - beta - t + p));
}
Path Lrl(double d, double alpha, double beta) {
  const double ca = std::cos(alpha), sa = std::sin(alpha), cb = std::cos(beta), sb = std::sin(beta);
  const double tmp = .125 * (6. - d * d + 2. * (ca * cb + sa * sb - d * (sa - sb)));
  if (!(std::fabs(tmp) < 1.)) return {};
  const double p = kTwoPi - std::acos(tmp);
  const double theta = std::atan2(-ca + cb, d + sa - sb);
  const double t = Mod2Pi(-alpha + theta + .5 * p);
  return Path(Type(5), t, p, Mod2Pi(beta - alpha - t + p));
}

Path Shortest(double d, double alpha, double beta) {
  if (d < kEps && std::fabs(alpha - beta) < kEps) return Path(Type(0), 0, d, 0);
  Path best = Lsl(d, alpha, beta);
  for (Path (*word)(double, double, double) : {Rsr, Rsl, Lsr, Rlr, Lrl}) {
    const Path p = word(d, alpha, beta);
    if (p.length() < best.length()) best = p;
  }
  return best;
}

}  // namespace

DubinsStateSpace::DubinsPath DubinsStateSpace::Path(const ob::State* a, const ob::State* b) const {
  const auto* s1 = a->as<StateType>();
  const auto* s2 = b->as<StateType>();
  const double dx = s2->getX() - s1->getX(), dy = s2->getY() - s1->getY();
  const double d = std::sqrt(dx * dx + dy * dy) / rho_, th = std::atan2(dy, dx);
  return Shortest(d, Mod2Pi(s1->getYaw() - th), Mod2Pi(s2->getYaw() - th));
}

double DubinsStateSpace::distance(const ob::State* a, const ob::State* b) const {
  if (isSymmetric_) return rho_ * std::min(Path(a, b).length(), Path(b, a).length());
  return rho_ * Path(a, b).length();
}

void DubinsStateSpace::interpolate(const ob::State* from, const ob::State* to, double t, ob::State* state) const {
  bool first_time = true;
  DubinsPath path;
  interpolate(from, to, t, first_time, path, state);
}

void DubinsStateSpace::interpolate(const ob::State* from, const ob::State* to, double t, bool& first_time,
                                   DubinsPath& path, ob::State* state) const {
  if (first_time) {
    if (t >= 1.) {
      if (to != state) copyState(state, to);
      return;
    }
    if (t <= 0.) {
      if (from != state) copyState(state, from);
      return;
    }
    path = Path(from, to);
    if (isSymmetric_) {
      DubinsPath back = Path(to, from);
      if (back.length() < path.length()) {
        back.reverse_ = true;
        path = back;
      }
    }
    first_time = false;
  }
  ob::DubinsStateSpace::interpolate(from, path, t, state);  // OMPL's own integration along the words
}

}  // namespace cairn::planning::detail
