#include "cairn/geometry/stewart_workspace.h"

#include <cmath>

namespace cairn::geometry {

void DefaultWorkspaceBox(const StewartPlatform& p, Eigen::Vector3d* lo, Eigen::Vector3d* hi) {
  double rb = 0, plate_z = 0;
  for (int i = 0; i < 6; ++i) {
    rb = std::max(rb, p.p_BBi[i].head<2>().norm());
    plate_z = std::max(plate_z, -p.p_PPi[i].z());
  }
  const double r = rb + p.leg_max;
  *lo = Eigen::Vector3d(-r, -r, 0.0);
  *hi = Eigen::Vector3d(r, r, p.leg_max + plate_z);
}

WorkspaceGrid ReachablePositions(const StewartPlatform& p, const Eigen::Vector3d& rpy,
                                 const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                 double resolution, long max_cells) {
  WorkspaceGrid g;
  if (!(resolution > 0) || !lo.allFinite() || !hi.allFinite() || (hi - lo).minCoeff() <= 0)
    return g;
  const Eigen::Vector3d n = ((hi - lo) / resolution).array().ceil();
  if (n.prod() > static_cast<double>(max_cells)) return g;
  g.min_corner = lo;
  g.resolution = resolution;
  g.nx = static_cast<int>(n.x());
  g.ny = static_cast<int>(n.y());
  g.nz = static_cast<int>(n.z());
  g.max_corner = lo + resolution * n;
  g.reachable.assign(static_cast<size_t>(g.nx) * g.ny * g.nz, 0);
  PlatformPose pose;
  pose.rpy = rpy;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        pose.p_BP = g.Centre(i, j, k);
        // Cheap leg-length test first: most of the box is out of reach.
        const LegVector L = LegLengths(p, pose);
        if (L.minCoeff() < p.leg_min || L.maxCoeff() > p.leg_max) continue;
        if (!CheckPose(p, pose).empty()) continue;
        g.reachable[(static_cast<size_t>(k) * g.ny + j) * g.nx + i] = 1;
        ++g.count;
      }
  g.volume = g.count * resolution * resolution * resolution;
  return g;
}

OrientationRange OrientationRangeAt(const StewartPlatform& p, const Eigen::Vector3d& position,
                                    double tolerance) {
  OrientationRange r;
  PlatformPose pose;
  pose.p_BP = position;
  r.feasible_at_zero = CheckPose(p, pose).empty();
  if (!r.feasible_at_zero) return r;
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign : {-1, 1}) {
      double ok = 0.0, bad = M_PI;
      PlatformPose q = pose;
      q.rpy[axis] = sign * bad;
      if (CheckPose(p, q).empty()) ok = bad;  // feasible all the way round
      while (bad - ok > tolerance && ok < M_PI) {
        const double mid = 0.5 * (ok + bad);
        q.rpy[axis] = sign * mid;
        (CheckPose(p, q).empty() ? ok : bad) = mid;
      }
      (sign < 0 ? r.min_angle : r.max_angle)[axis] = sign * ok;
    }
  }
  return r;
}

}  // namespace cairn::geometry
