#pragma once
// Crater polygons: representation, validation and basic measures.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "cairn/common/full_precision.h"
#include "cairn/common/result.h"
#include "cairn/geometry/vec2.h"

namespace cairn::geometry {

/// A closed polygon boundary; the last vertex connects back to the first (not repeated).
using Ring = std::vector<Vec2>;

/// A region: one outer boundary (counter-clockwise) and holes (clockwise). With this orientation
/// the region's interior is always on the left of every directed boundary edge.
struct PolygonWithHoles {
  Ring outer;
  std::vector<Ring> holes;
};

/// Signed area (shoelace); > 0 for counter-clockwise rings.
double SignedArea(const Ring& ring);

/// Minimum Euclidean distance from p to the boundary of `ring`.
double DistanceToRingBoundary(const Ring& ring, Vec2 p);

/// True when p is strictly inside the simple polygon `ring` (boundary excluded, up to rounding).
bool RingContains(const Ring& ring, Vec2 p);

/// Distance from p to the closed region bounded by `ring` (0 inside).
double DistanceToPolygon(const Ring& ring, Vec2 p);

/// Distance from segment ab to the closed region bounded by `ring` (0 if they meet).
double SegmentDistanceToPolygon(const Ring& ring, Vec2 a, Vec2 b);

/// Distance between two segments.
double SegmentSegmentDistance(Vec2 a, Vec2 b, Vec2 c, Vec2 d);

/// Validates a crater polygon given by a user: at least 3 vertices, finite coordinates, no
/// zero-length edge, non-zero area, no self-intersection. Returns an error message naming the
/// polygon (`index`) and, for crossings, both edges with full-precision coordinates; ok otherwise.
Status ValidatePolygon(const Ring& ring, int index);

/// Returns a copy of `ring` oriented counter-clockwise.
Ring CounterClockwise(Ring ring);

/// Ear-clipping triangulation of a simple polygon (any orientation): n - 2 triangles as index
/// triples into `ring`, counter-clockwise. Requires a polygon that passed ValidatePolygon.
std::vector<std::array<int, 3>> TriangulateSimplePolygon(const Ring& ring);

using ::cairn::FullPrecision;  // common/full_precision.h
/// A point as "(x, y)" at FullPrecision.
std::string FullPrecision(Vec2 p);

}  // namespace cairn::geometry
