#pragma once
// A plain 2-D vector for planar planning. Kept tiny and header-only so that planning's hot
// loops (visibility tests) inline; Eigen is used where real linear algebra is needed.
#include <cmath>

namespace cairn::geometry {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
inline bool operator==(Vec2 a, Vec2 b) { return a.x == b.x && a.y == b.y; }
inline bool operator!=(Vec2 a, Vec2 b) { return !(a == b); }
inline double Dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
/// z-component of the 3-D cross product; > 0 when b is counter-clockwise from a.
inline double Cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double Norm(Vec2 a) { return std::hypot(a.x, a.y); }
inline double Distance(Vec2 a, Vec2 b) { return Norm(a - b); }
/// Twice the signed area of triangle abc; > 0 for a left turn a->b->c.
inline double Orient(Vec2 a, Vec2 b, Vec2 c) { return Cross(b - a, c - a); }
inline bool IsFinite(Vec2 a) { return std::isfinite(a.x) && std::isfinite(a.y); }

}  // namespace cairn::geometry
