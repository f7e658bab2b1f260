#pragma once
#include <atomic>
#include <chrono>
#include <optional>
// Union and growth of crater polygons (Crane & Nease 2A/1, "Off-line path planning": obstacles
// are expanded by the radius of the circle that circumscribes the vehicle, which is then treated
// as a point). Implemented with CGAL's exact Boolean set operations and Minkowski sums; CGAL is
// confined to one translation unit (src/detail/cgal_ops.cc).
#include <vector>

#include "cairn/geometry/polygon.h"

namespace cairn::geometry {

struct GrowthOptions {
  /// Radius of the circle circumscribing the vehicle [m]; >= 0.
  double radius = 0.0;
  /// Maximum distance by which the grown boundary may exceed the true disc offset [m]. The disc
  /// is replaced by the regular N-gon whose *inscribed* circle has radius `radius`, so the grown
  /// region always contains the exact offset; N is chosen so that the N-gon's corners stick out
  /// by at most `chord_tolerance`.
  double chord_tolerance = 0.02;
};

/// Number of sides of the circumscribing regular polygon used for `options` (8..512).
int OffsetPolygonSides(const GrowthOptions& options);

/// Regular polygon (counter-clockwise, centred at the origin) whose inscribed circle has radius
/// `apothem`, with `sides` sides.
Ring CircumscribedRegularPolygon(double apothem, int sides);

/// Convex hull of a point set (CGAL convex_hull_2), counter-clockwise, without collinear points.
/// Fewer than three distinct non-collinear points give fewer than three vertices.
Ring ConvexHull(const std::vector<Vec2>& points);

/// Union of simple polygons (any orientation). The result's regions are disjoint.
std::vector<PolygonWithHoles> UnionPolygons(const std::vector<Ring>& polygons);

/// Union of the polygons, each grown by the disc of `options.radius` (approximated from outside),
/// then unioned again. Input polygons must already be valid (see ValidatePolygon).
std::vector<PolygonWithHoles> GrowObstacles(const std::vector<Ring>& polygons,
                                            const GrowthOptions& options);

/// As GrowObstacles, but gives up once `deadline` has passed or `*cancel` is set (checked before
/// the first union and between the per-region Minkowski sums, the slow part: CGAL's exact
/// arithmetic) and returns nullopt.
std::optional<std::vector<PolygonWithHoles>> GrowObstaclesBefore(
    const std::vector<Ring>& polygons, const GrowthOptions& options,
    std::chrono::steady_clock::time_point deadline, const std::atomic<bool>* cancel = nullptr);

}  // namespace cairn::geometry
