#pragma once
// A 3-3 (octahedral) Stewart platform: base triangle of radius 1 m, top triangle of radius 0.5 m
// turned by 60 degrees, legs 0.5..2 m, home 1 m up. Its forward kinematics has the closed form of
// 2C/2 (IsOctahedral), so tests and benchmarks share it.
#include <cmath>

#include <Eigen/Core>

#include "cairn/geometry/stewart.h"

namespace cairn::testing {

inline geometry::StewartPlatform OctahedralPlatform() {
  geometry::StewartPlatform p;
  for (int k = 0; k < 3; ++k) {
    const double a = 2 * M_PI * k / 3, b = a + M_PI / 3;
    // Top vertex k joins base vertices k and k+1.
    p.p_PPi[2 * k] = p.p_PPi[2 * k + 1] = Eigen::Vector3d(0.5 * std::cos(b), 0.5 * std::sin(b), 0);
    p.p_BBi[2 * k] = Eigen::Vector3d(std::cos(a), std::sin(a), 0);
    p.p_BBi[2 * k + 1] = Eigen::Vector3d(std::cos(a + 2 * M_PI / 3), std::sin(a + 2 * M_PI / 3), 0);
    p.base_axis_B[2 * k] = p.base_axis_B[2 * k + 1] = Eigen::Vector3d::UnitZ();
    p.plate_axis_P[2 * k] = p.plate_axis_P[2 * k + 1] = -Eigen::Vector3d::UnitZ();
  }
  p.leg_min = 0.5;
  p.leg_max = 2.0;
  p.base_joint_max = p.plate_joint_max = M_PI;
  p.home.p_BP = {0, 0, 1.0};
  return p;
}

}  // namespace cairn::testing
