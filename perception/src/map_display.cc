#include "cairn/perception/map_display.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cairn::perception {

namespace {

// No occupied voxel among the 26 around `c` (a leaf of voxel size): octomap_server's isSpeckleNode.
bool IsSpeckle(const WorldModel& map, const Eigen::Vector3d& c) {
  const double r = map.resolution();
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if ((dx || dy || dz) && map.At(c + r * Eigen::Vector3d(dx, dy, dz)) == Occupancy::kOccupied) return false;
  return true;
}

}  // namespace

MapDisplay DisplayOf(const WorldModel& map, double min_z, double max_z, bool filter_speckles) {
  std::vector<LeafView> leaves;
  map.ForEachLeaf([&](const LeafView& l) { leaves.push_back(l); });
  MapDisplay d;
  const double r = map.resolution();
  OccupancyGrid& g = d.projected;
  g.resolution = r;
  if (leaves.empty()) return d;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(kInf), hi = -lo;
  for (const auto& l : leaves) {
    const Eigen::Vector3d half = Eigen::Vector3d::Constant(l.size / 2);
    lo = lo.cwiseMin(l.center - half);
    hi = hi.cwiseMax(l.center + half);
  }
  d.min_z = lo.z(), d.max_z = hi.z();
  // Leaf corners lie on the voxel lattice: rounding to whole cells undoes float error in centres.
  const auto cell = [&](double metric, double origin) { return static_cast<long>(std::lround((metric - origin) / r)); };
  g.x0 = lo.x(), g.y0 = lo.y();
  g.width = static_cast<int>(cell(hi.x(), g.x0)), g.height = static_cast<int>(cell(hi.y(), g.y0));
  g.data.assign(static_cast<size_t>(g.width) * g.height, -1);
  for (const auto& l : leaves) {
    if (!(l.center.z() + l.size / 2 > min_z && l.center.z() - l.size / 2 < max_z)) continue;
    if (filter_speckles && l.occupied && l.depth == 16 && IsSpeckle(map, l.center)) continue;
    if (l.occupied) d.occupied_by_depth[static_cast<size_t>(std::clamp(l.depth, 0, 16))].push_back(l.center);
    const long i0 = cell(l.center.x() - l.size / 2, g.x0), j0 = cell(l.center.y() - l.size / 2, g.y0);
    const long n = std::max(1L, std::lround(l.size / r));
    for (long j = std::max(0L, j0); j < std::min<long>(g.height, j0 + n); ++j)
      for (long i = std::max(0L, i0); i < std::min<long>(g.width, i0 + n); ++i) {
        int8_t& c = g.data[static_cast<size_t>(j) * g.width + i];
        if (l.occupied) c = 100;
        else if (c == -1) c = 0;
      }
  }
  return d;
}

}  // namespace cairn::perception
