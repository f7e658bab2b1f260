#include "cairn/geometry/polygon.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <unordered_map>

namespace cairn::geometry {
namespace {

double PointSegmentDistance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double len2 = Dot(ab, ab);
  double t = len2 > 0.0 ? Dot(p - a, ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return Distance(p, a + t * ab);
}

int Sign(double v) { return (v > 0.0) - (v < 0.0); }

bool OnSegment(Vec2 a, Vec2 b, Vec2 p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}

// Closed-segment intersection test (touching counts).
bool SegmentsIntersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const int o1 = Sign(Orient(a, b, c));
  const int o2 = Sign(Orient(a, b, d));
  const int o3 = Sign(Orient(c, d, a));
  const int o4 = Sign(Orient(c, d, b));
  if (o1 != o2 && o3 != o4) return true;
  if (o1 == 0 && OnSegment(a, b, c)) return true;
  if (o2 == 0 && OnSegment(a, b, d)) return true;
  if (o3 == 0 && OnSegment(c, d, a)) return true;
  if (o4 == 0 && OnSegment(c, d, b)) return true;
  return false;
}

std::string EdgeText(const Ring& r, size_t i) {
  const size_t j = (i + 1) % r.size();
  return "edge " + std::to_string(i) + " " + FullPrecision(r[i]) + "-" + FullPrecision(r[j]);
}

// Finds a pair of edges that meet other than at their shared vertex. Uses a uniform grid so the
// cost is near-linear for ordinary polygons.
std::optional<std::pair<size_t, size_t>> FindSelfIntersection(const Ring& r) {
  const size_t n = r.size();
  double min_x = r[0].x, max_x = r[0].x, min_y = r[0].y, max_y = r[0].y;
  for (const Vec2& p : r) {
    min_x = std::min(min_x, p.x);
    max_x = std::max(max_x, p.x);
    min_y = std::min(min_y, p.y);
    max_y = std::max(max_y, p.y);
  }
  const double extent = std::max({max_x - min_x, max_y - min_y, 1e-300});
  const int cells_per_side =
      std::clamp(static_cast<int>(std::sqrt(static_cast<double>(n))), 1, 2048);
  const double cell = extent / cells_per_side * (1.0 + 1e-9);
  auto cell_of = [&](double v, double lo) {
    return std::clamp(static_cast<int>((v - lo) / cell), 0, cells_per_side - 1);
  };
  std::unordered_map<long long, std::vector<size_t>> grid;
  grid.reserve(n * 2);
  for (size_t i = 0; i < n; ++i) {
    const Vec2 a = r[i], b = r[(i + 1) % n];
    const int x0 = cell_of(std::min(a.x, b.x), min_x), x1 = cell_of(std::max(a.x, b.x), min_x);
    const int y0 = cell_of(std::min(a.y, b.y), min_y), y1 = cell_of(std::max(a.y, b.y), min_y);
    for (int cx = x0; cx <= x1; ++cx)
      for (int cy = y0; cy <= y1; ++cy)
        grid[static_cast<long long>(cx) * 4096 + cy].push_back(i);
  }
  std::optional<std::pair<size_t, size_t>> best;
  for (const auto& [key, edges] : grid) {
    for (size_t u = 0; u < edges.size(); ++u) {
      for (size_t v = u + 1; v < edges.size(); ++v) {
        size_t i = std::min(edges[u], edges[v]), j = std::max(edges[u], edges[v]);
        const Vec2 a = r[i], b = r[(i + 1) % n], c = r[j], d = r[(j + 1) % n];
        const bool adjacent = (j == i + 1) || (i == 0 && j == n - 1);
        bool bad = false;
        if (adjacent) {
          // Adjacent edges share one vertex; they are bad only if they fold back onto each other.
          const Vec2 shared = (j == i + 1) ? b : a;
          const Vec2 p = (j == i + 1) ? a : b;
          const Vec2 q = (j == i + 1) ? d : c;
          bad = Orient(p, shared, q) == 0.0 && Dot(p - shared, q - shared) > 0.0;
        } else {
          bad = SegmentsIntersect(a, b, c, d);
        }
        if (bad && (!best || std::make_pair(i, j) < *best)) best = std::make_pair(i, j);
      }
    }
  }
  return best;
}

}  // namespace

std::string FullPrecision(Vec2 p) { return "(" + FullPrecision(p.x) + ", " + FullPrecision(p.y) + ")"; }

double SignedArea(const Ring& ring) {
  double twice = 0.0;
  for (size_t i = 0, n = ring.size(); i < n; ++i) twice += Cross(ring[i], ring[(i + 1) % n]);
  return 0.5 * twice;
}

double DistanceToRingBoundary(const Ring& ring, Vec2 p) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0, n = ring.size(); i < n; ++i)
    best = std::min(best, PointSegmentDistance(p, ring[i], ring[(i + 1) % n]));
  return best;
}

bool RingContains(const Ring& ring, Vec2 p) {
  bool inside = false;
  for (size_t i = 0, n = ring.size(), j = n - 1; i < n; j = i++) {
    const Vec2 a = ring[i], b = ring[j];
    if ((a.y > p.y) != (b.y > p.y)) {
      const double x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
      if (p.x < x) inside = !inside;
    }
  }
  return inside;
}

double DistanceToPolygon(const Ring& ring, Vec2 p) {
  if (RingContains(ring, p)) return 0.0;
  return DistanceToRingBoundary(ring, p);
}

double SegmentSegmentDistance(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  if (SegmentsIntersect(a, b, c, d)) return 0.0;
  return std::min({PointSegmentDistance(a, c, d), PointSegmentDistance(b, c, d),
                   PointSegmentDistance(c, a, b), PointSegmentDistance(d, a, b)});
}

double SegmentDistanceToPolygon(const Ring& ring, Vec2 a, Vec2 b) {
  if (RingContains(ring, a) || RingContains(ring, b)) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0, n = ring.size(); i < n; ++i)
    best = std::min(best, SegmentSegmentDistance(a, b, ring[i], ring[(i + 1) % n]));
  return best;
}

Ring CounterClockwise(Ring ring) {
  if (SignedArea(ring) < 0.0) std::reverse(ring.begin(), ring.end());
  return ring;
}

Status ValidatePolygon(const Ring& ring, int index) {
  const std::string name = "crater " + std::to_string(index);
  if (ring.size() < 3) {
    return Error{name + " has " + std::to_string(ring.size()) + " vertices; at least 3 are required"};
  }
  for (size_t i = 0; i < ring.size(); ++i) {
    if (!IsFinite(ring[i])) {
      return Error{name + " vertex " + std::to_string(i) + " is not finite: " + FullPrecision(ring[i])};
    }
  }
  for (size_t i = 0; i < ring.size(); ++i) {
    const size_t j = (i + 1) % ring.size();
    if (ring[i] == ring[j]) {
      return Error{name + " has a zero-length edge: vertices " + std::to_string(i) + " and " +
             std::to_string(j) + " are both " + FullPrecision(ring[i])};
    }
  }
  if (auto hit = FindSelfIntersection(ring)) {
    return Error{name + " is self-intersecting: " + EdgeText(ring, hit->first) + " meets " +
           EdgeText(ring, hit->second)};
  }
  const double area = SignedArea(ring);
  if (!(std::abs(area) > 0.0) || !std::isfinite(area)) {
    return Error{name + " is degenerate: signed area " + FullPrecision(area)};
  }
  return Status();
}

std::vector<std::array<int, 3>> TriangulateSimplePolygon(const Ring& ring_in) {
  const Ring ring = CounterClockwise(ring_in);
  const bool flipped = SignedArea(ring_in) < 0;
  const int n = static_cast<int>(ring.size());
  auto original = [&](int i) { return flipped ? n - 1 - i : i; };  // CounterClockwise reverses
  std::vector<int> idx(n);
  for (int i = 0; i < n; ++i) idx[i] = i;
  std::vector<std::array<int, 3>> out;
  auto cross = [](Vec2 a, Vec2 b, Vec2 c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); };
  int guard = 0;
  while (idx.size() > 3 && guard++ < 10 * n * n) {
    bool clipped = false;
    const int m = static_cast<int>(idx.size());
    for (int k = 0; k < m; ++k) {
      const int i0 = idx[(k + m - 1) % m], i1 = idx[k], i2 = idx[(k + 1) % m];
      const Vec2 a = ring[i0], b = ring[i1], c = ring[i2];
      if (cross(a, b, c) <= 0) continue;  // reflex or degenerate corner
      bool empty = true;
      for (int j : idx) {
        if (j == i0 || j == i1 || j == i2) continue;
        const Vec2 p = ring[j];
        if (cross(a, b, p) >= 0 && cross(b, c, p) >= 0 && cross(c, a, p) >= 0) {
          empty = false;
          break;
        }
      }
      if (!empty) continue;
      out.push_back({original(i0), original(i1), original(i2)});
      idx.erase(idx.begin() + k);
      clipped = true;
      break;
    }
    if (!clipped) break;  // numerically degenerate remainder: fan it
  }
  for (size_t k = 1; k + 1 < idx.size(); ++k) out.push_back({original(idx[0]), original(idx[k]), original(idx[k + 1])});
  return out;
}

}  // namespace cairn::geometry
