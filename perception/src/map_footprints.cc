#include "cairn/perception/map_footprints.h"

#include <cmath>
#include <unordered_set>

#include "cairn/geometry/obstacle_growth.h"

namespace cairn::perception {
namespace {

struct Cell {
  int64_t i, j;
  bool operator==(const Cell& o) const { return i == o.i && j == o.j; }
};
struct CellHash {
  size_t operator()(const Cell& c) const { return std::hash<int64_t>()(c.i * 73856093LL ^ c.j * 19349663LL); }
};

}  // namespace

Status ValidateFootprintOptions(const FootprintOptions& o) {
  if (!std::isfinite(o.z_min) || !std::isfinite(o.z_max) || !(o.z_min < o.z_max))
    return Error{"map_z_min must be below map_z_max, both finite (got " + geometry::FullPrecision(o.z_min) + ", " +
           geometry::FullPrecision(o.z_max) + ")"};
  if (o.max_footprints < 1) return Error{"max_footprints must be positive"};
  if (!(std::isfinite(o.tile) && o.tile > 0)) return Error{"tile must be positive, got " + geometry::FullPrecision(o.tile)};
  return Status();
}

Status MapFootprints(const WorldModel& map, const FootprintOptions& o,
                     std::vector<geometry::Ring>* footprints) {
  CAIRN_RETURN_IF_ERROR(ValidateFootprintOptions(o));
  footprints->clear();
  const double r = map.resolution();
  const auto leaves = map.SensorOccupiedLeaves(Eigen::Vector3d(-INFINITY, -INFINITY, o.z_min),
                                               Eigen::Vector3d(INFINITY, INFINITY, o.z_max));
  // Ground-plane cells of the map's resolution under every leaf that reaches into the band.
  std::unordered_set<Cell, CellHash> cells;
  for (const auto& [c, size] : leaves) {
    if (c.z() + size / 2 <= o.z_min || c.z() - size / 2 >= o.z_max) continue;
    const int64_t i0 = std::llround((c.x() - size / 2) / r), j0 = std::llround((c.y() - size / 2) / r);
    const int64_t n = std::max<int64_t>(1, std::llround(size / r));
    for (int64_t i = i0; i < i0 + n; ++i)
      for (int64_t j = j0; j < j0 + n; ++j) cells.insert({i, j});
  }
  // 8-connected groups within each tile, each to the hull of its cells' corners.
  const int64_t tile_cells = std::max<int64_t>(1, std::llround(o.tile / r));
  auto tile_of = [&](const Cell& c) {
    auto div = [&](int64_t v) { return v >= 0 ? v / tile_cells : -((-v - 1) / tile_cells) - 1; };
    return Cell{div(c.i), div(c.j)};
  };
  std::unordered_set<Cell, CellHash> seen;
  std::vector<Cell> stack;
  for (const Cell& start : cells) {
    if (seen.count(start)) continue;
    if (static_cast<int>(footprints->size()) == o.max_footprints)
      return Error{"the map has more than " + std::to_string(o.max_footprints) + " obstacle footprints between z = " +
             geometry::FullPrecision(o.z_min) + " and " + geometry::FullPrecision(o.z_max) + " m"};
    std::vector<geometry::Vec2> corners;
    stack.assign(1, start);
    seen.insert(start);
    while (!stack.empty()) {
      const Cell c = stack.back();
      stack.pop_back();
      for (int di = 0; di <= 1; ++di)
        for (int dj = 0; dj <= 1; ++dj) corners.push_back({double(c.i + di) * r, double(c.j + dj) * r});
      for (int64_t di = -1; di <= 1; ++di)
        for (int64_t dj = -1; dj <= 1; ++dj) {
          const Cell nb{c.i + di, c.j + dj};
          if (tile_of(nb) == tile_of(start) && cells.count(nb) && seen.insert(nb).second) stack.push_back(nb);
        }
    }
    footprints->push_back(geometry::ConvexHull(corners));
  }
  return Status();
}

}  // namespace cairn::perception
