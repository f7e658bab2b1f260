#pragma once
// Workspace of a Stewart platform (1A/3 constraints): reachable plate positions at a fixed
// orientation on a grid, and the orientation range about each axis at a fixed position.
#include <vector>

#include "cairn/geometry/stewart.h"

namespace cairn::geometry {

struct WorkspaceGrid {
  Eigen::Vector3d min_corner, max_corner;
  double resolution = 0;
  int nx = 0, ny = 0, nz = 0;
  std::vector<char> reachable;  // x fastest, then y, then z
  int count = 0;
  double volume = 0;  // count * resolution^3 [m^3]
  bool At(int i, int j, int k) const { return reachable[(static_cast<size_t>(k) * ny + j) * nx + i]; }
  Eigen::Vector3d Centre(int i, int j, int k) const {
    return min_corner + resolution * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
  }
};

/// Cells whose centre pose (position, rpy) satisfies every constraint. `max_cells` bounds the
/// work; a larger grid is refused by returning an empty grid (nx = 0).
WorkspaceGrid ReachablePositions(const StewartPlatform& platform, const Eigen::Vector3d& rpy,
                                 const Eigen::Vector3d& min_corner,
                                 const Eigen::Vector3d& max_corner, double resolution,
                                 long max_cells = 4000000);

/// Default box: x, y within +-(R_base + leg_max), z in [0, leg_max + plate offset].
void DefaultWorkspaceBox(const StewartPlatform& platform, Eigen::Vector3d* min_corner,
                         Eigen::Vector3d* max_corner);

/// Largest feasible rotation about each base axis (roll, pitch, yaw), alone, in each direction,
/// at `position`, found by bisection to `tolerance` [rad] (the feasible set along one axis is
/// taken as an interval around 0). Entries are 0 if the un-rotated pose itself is infeasible.
struct OrientationRange {
  Eigen::Vector3d min_angle = Eigen::Vector3d::Zero(), max_angle = Eigen::Vector3d::Zero();
  bool feasible_at_zero = false;
};
OrientationRange OrientationRangeAt(const StewartPlatform& platform,
                                    const Eigen::Vector3d& position, double tolerance = 1e-4);

}  // namespace cairn::geometry
