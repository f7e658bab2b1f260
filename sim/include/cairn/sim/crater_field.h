#pragma once
// Seeded random crater fields for property tests, benchmarks and `cairn bench-planners` (header
// only: geometry is all it needs).
#include <cmath>
#include <random>
#include <vector>

#include "cairn/geometry/polygon.h"

namespace cairn::sim {

using geometry::Ring;
using geometry::Vec2;

/// Star-shaped polygon (simple by construction); every `concave_every`-th vertex is notched.
inline Ring StarPolygon(std::mt19937& rng, Vec2 c, double radius, int vertices, bool concave) {
  std::uniform_real_distribution<double> jitter(0.8, 1.0), phase(0.0, 2 * M_PI);
  const double a0 = phase(rng);
  Ring ring;
  for (int k = 0; k < vertices; ++k) {
    const double a = a0 + 2 * M_PI * k / vertices;
    double r = radius * jitter(rng);
    if (concave && k % 3 == 1) r *= 0.45;
    ring.push_back(c + r * Vec2{std::cos(a), std::sin(a)});
  }
  return ring;
}

/// `count` craters in the square [0, size]^2, possibly overlapping, about half concave.
inline std::vector<Ring> RandomCraterField(uint32_t seed, int count, double size, double min_r,
                                           double max_r, int min_vertices = 5,
                                           int max_vertices = 10) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, size), ur(min_r, max_r);
  std::uniform_int_distribution<int> un(min_vertices, max_vertices);
  std::vector<Ring> craters;
  for (int i = 0; i < count; ++i)
    craters.push_back(StarPolygon(rng, {u(rng), u(rng)}, ur(rng), un(rng), i % 2 == 1));
  return craters;
}

}  // namespace cairn::sim
