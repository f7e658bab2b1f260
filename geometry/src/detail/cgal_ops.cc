// The only translation unit that includes CGAL (keeps cold builds short and CGAL out of every
// public header). Exact constructions make the Boolean operations and Minkowski sums robust for
// overlapping and touching craters; results are rounded to double at the end.
#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>
#include <CGAL/minkowski_sum_2.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>

#include "cairn/geometry/obstacle_growth.h"

namespace cairn::geometry {
namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using CPoint = K::Point_2;
using CPolygon = CGAL::Polygon_2<K>;
using CPolygonWithHoles = CGAL::Polygon_with_holes_2<K>;
using CPolygonSet = CGAL::Polygon_set_2<K>;

CPolygon ToCgal(const Ring& ring) {
  CPolygon poly;
  for (const Vec2& p : ring) poly.push_back(CPoint(p.x, p.y));
  if (poly.orientation() == CGAL::CLOCKWISE) poly.reverse_orientation();
  return poly;
}

Ring ToRing(const CPolygon& poly) {
  Ring ring;
  ring.reserve(poly.size());
  for (auto it = poly.vertices_begin(); it != poly.vertices_end(); ++it) {
    const Vec2 p{CGAL::to_double(it->x()), CGAL::to_double(it->y())};
    // Rounding may merge exact vertices that were distinct; drop the duplicates.
    if (ring.empty() || ring.back() != p) ring.push_back(p);
  }
  while (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
  return ring;
}

std::vector<PolygonWithHoles> Extract(const CPolygonSet& set) {
  std::vector<CPolygonWithHoles> regions;
  set.polygons_with_holes(std::back_inserter(regions));
  std::vector<PolygonWithHoles> out;
  out.reserve(regions.size());
  for (const CPolygonWithHoles& region : regions) {
    PolygonWithHoles pwh;
    pwh.outer = ToRing(region.outer_boundary());
    if (SignedArea(pwh.outer) < 0) std::reverse(pwh.outer.begin(), pwh.outer.end());
    for (auto h = region.holes_begin(); h != region.holes_end(); ++h) {
      Ring hole = ToRing(*h);
      if (hole.size() < 3) continue;
      if (SignedArea(hole) > 0) std::reverse(hole.begin(), hole.end());
      pwh.holes.push_back(std::move(hole));
    }
    if (pwh.outer.size() >= 3) out.push_back(std::move(pwh));
  }
  return out;
}

}  // namespace

int OffsetPolygonSides(const GrowthOptions& options) {
  if (!(options.radius > 0.0)) return 0;
  const double tol = std::max(options.chord_tolerance, 1e-9 * options.radius);
  // Corner distance of a regular N-gon with apothem r is r / cos(pi/N); we want
  // r / cos(pi/N) - r <= tol  <=>  N >= pi / acos(r / (r + tol)).
  const double n = M_PI / std::acos(options.radius / (options.radius + tol));
  return std::clamp(static_cast<int>(std::ceil(n)), 8, 512);
}

Ring CircumscribedRegularPolygon(double apothem, int sides) {
  Ring ring;
  const double corner = apothem / std::cos(M_PI / sides);
  for (int k = 0; k < sides; ++k) {
    const double a = (2.0 * k + 1.0) * M_PI / sides;  // edge midpoints at angles 2k*pi/N
    ring.push_back({corner * std::cos(a), corner * std::sin(a)});
  }
  return ring;
}

Ring ConvexHull(const std::vector<Vec2>& points) {
  // Inexact constructions suffice: the hull only selects input points.
  using IK = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::vector<IK::Point_2> in, out;
  in.reserve(points.size());
  for (const auto& p : points) in.emplace_back(p.x, p.y);
  CGAL::convex_hull_2(in.begin(), in.end(), std::back_inserter(out));
  Ring ring;
  ring.reserve(out.size());
  for (const auto& p : out) ring.push_back({p.x(), p.y()});
  return ring;
}

std::vector<PolygonWithHoles> UnionPolygons(const std::vector<Ring>& polygons) {
  std::vector<CPolygon> cgal_polygons;
  cgal_polygons.reserve(polygons.size());
  for (const Ring& ring : polygons) cgal_polygons.push_back(ToCgal(ring));
  CPolygonSet set;
  set.join(cgal_polygons.begin(), cgal_polygons.end());
  return Extract(set);
}

std::optional<std::vector<PolygonWithHoles>> GrowObstaclesBefore(
    const std::vector<Ring>& polygons, const GrowthOptions& options,
    std::chrono::steady_clock::time_point deadline, const std::atomic<bool>* cancel) {
  if (!(options.radius >= 0.0) || !std::isfinite(options.radius)) {
    throw std::invalid_argument("GrowObstacles: radius must be finite and >= 0");
  }
  auto late = [&] { return (cancel && cancel->load()) || std::chrono::steady_clock::now() > deadline; };
  if (late()) return std::nullopt;
  std::vector<CPolygon> cgal_polygons;
  for (const Ring& ring : polygons) cgal_polygons.push_back(ToCgal(ring));
  CPolygonSet merged;
  merged.join(cgal_polygons.begin(), cgal_polygons.end());
  if (options.radius == 0.0) return Extract(merged);

  // A hair of extra apothem absorbs the final rounding to double, so that every grown edge stays
  // at least `radius` from its crater after conversion.
  const double apothem = options.radius * (1.0 + 1e-9) + 1e-9;
  const CPolygon disc = ToCgal(CircumscribedRegularPolygon(apothem, OffsetPolygonSides(options)));
  std::vector<CPolygonWithHoles> regions;
  merged.polygons_with_holes(std::back_inserter(regions));
  std::vector<CPolygonWithHoles> grown;
  grown.reserve(regions.size());
  for (const CPolygonWithHoles& region : regions) {
    if (late()) return std::nullopt;
    grown.push_back(CGAL::minkowski_sum_2(region, disc));
  }
  if (late()) return std::nullopt;
  CPolygonSet result;
  result.join(grown.begin(), grown.end());
  return Extract(result);
}

std::vector<PolygonWithHoles> GrowObstacles(const std::vector<Ring>& polygons,
                                            const GrowthOptions& options) {
  return *GrowObstaclesBefore(polygons, options, std::chrono::steady_clock::time_point::max());
}

}  // namespace cairn::geometry
