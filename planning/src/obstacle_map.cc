#include "cairn/planning/obstacle_map.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cairn::planning {
namespace {

using geometry::Cross;
using geometry::Dot;
using geometry::Orient;

// Strictly between p and q on the line pq (caller knows a is collinear).
bool StrictlyBetween(Vec2 p, Vec2 q, Vec2 a) {
  return Dot(a - p, q - p) > 0.0 && Dot(a - q, p - q) > 0.0;
}

}  // namespace

ObstacleMap::ObstacleMap(std::vector<geometry::PolygonWithHoles> regions)
    : regions_(std::move(regions)) {
  auto add_ring = [&](const geometry::Ring& ring) {
    const int base = static_cast<int>(points_.size());
    const int n = static_cast<int>(ring.size());
    for (int k = 0; k < n; ++k) {
      points_.push_back(ring[k]);
      prev_.push_back(base + (k + n - 1) % n);
      next_.push_back(base + (k + 1) % n);
    }
  };
  for (const auto& region : regions_) {
    add_ring(region.outer);
    for (const auto& hole : region.holes) add_ring(hole);
  }
  BuildGrid();
}

void ObstacleMap::BuildGrid() {
  const int n = num_vertices();
  if (n == 0) return;
  double min_x = points_[0].x, max_x = min_x, min_y = points_[0].y, max_y = min_y;
  double total_edge = 0.0;
  for (int i = 0; i < n; ++i) {
    min_x = std::min(min_x, points_[i].x);
    max_x = std::max(max_x, points_[i].x);
    min_y = std::min(min_y, points_[i].y);
    max_y = std::max(max_y, points_[i].y);
    total_edge += geometry::Distance(points_[i], points_[next_[i]]);
  }
  // About one edge per cell, and cells no smaller than the mean edge length.
  const double width = std::max(max_x - min_x, 1e-9), height = std::max(max_y - min_y, 1e-9);
  double cell = std::sqrt(width * height / n);
  cell = std::max(cell, total_edge / n);
  const double pad = 1e-7 * std::max({width, height, 1.0});
  origin_x_ = min_x - pad;
  origin_y_ = min_y - pad;
  nx_ = std::clamp(static_cast<int>(std::ceil((width + 2 * pad) / cell)), 1, 4096);
  ny_ = std::clamp(static_cast<int>(std::ceil((height + 2 * pad) / cell)), 1, 4096);
  cell_ = std::max((width + 2 * pad) / nx_, (height + 2 * pad) / ny_);
  inv_cell_ = 1.0 / cell_;

  auto cell_range = [&](double lo, double hi, double origin, int count, int* a, int* b) {
    *a = std::clamp(static_cast<int>(std::floor((lo - pad - origin) * inv_cell_)), 0, count - 1);
    *b = std::clamp(static_cast<int>(std::floor((hi + pad - origin) * inv_cell_)), 0, count - 1);
  };
  std::vector<int> counts(static_cast<size_t>(nx_) * ny_ + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    for (int e = 0; e < n; ++e) {
      const Vec2 a = points_[e], b = points_[next_[e]];
      int x0, x1, y0, y1;
      cell_range(std::min(a.x, b.x), std::max(a.x, b.x), origin_x_, nx_, &x0, &x1);
      cell_range(std::min(a.y, b.y), std::max(a.y, b.y), origin_y_, ny_, &y0, &y1);
      for (int cy = y0; cy <= y1; ++cy) {
        for (int cx = x0; cx <= x1; ++cx) {
          const size_t c = static_cast<size_t>(cy) * nx_ + cx;
          if (pass == 0) {
            ++counts[c + 1];
          } else {
            cell_edges_[counts[c]++] = e;
          }
        }
      }
    }
    if (pass == 0) {
      for (size_t c = 1; c < counts.size(); ++c) counts[c] += counts[c - 1];
      cell_start_ = counts;
      cell_edges_.assign(counts.back(), -1);
    }
  }
  cell_ends_.resize(cell_edges_.size());
  for (size_t k = 0; k < cell_edges_.size(); ++k)
    cell_ends_[k] = {points_[cell_edges_[k]], points_[next_[cell_edges_[k]]]};
}

bool ObstacleMap::IsConvex(int i) const {
  return Orient(points_[prev_[i]], points_[i], points_[next_[i]]) > 0.0;
}

bool ObstacleMap::Contains(Vec2 p) const {
  // Crossing parity over every ring: regions are disjoint and holes lie inside their outer ring,
  // so odd parity means inside an obstacle. Points on (or within rounding of) a boundary are free.
  bool inside = false;
  double boundary_distance = std::numeric_limits<double>::infinity();
  const int n = num_vertices();
  for (int i = 0; i < n; ++i) {
    const Vec2 a = points_[i], b = points_[next_[i]];
    if ((a.y > p.y) != (b.y > p.y)) {
      const double x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
      if (p.x < x) inside = !inside;
    }
    const Vec2 ab = b - a;
    const double t = std::clamp(Dot(p - a, ab) / std::max(Dot(ab, ab), 1e-300), 0.0, 1.0);
    boundary_distance = std::min(boundary_distance, geometry::Distance(p, a + t * ab));
  }
  const double scale = std::max({std::abs(p.x), std::abs(p.y), 1.0});
  return inside && boundary_distance > 1e-9 * scale;
}

double ObstacleMap::Clearance(Vec2 p) const {
  double nearest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < num_vertices(); ++i) {
    const Vec2 a = points_[i], b = points_[next_[i]];
    const Vec2 ab = b - a;
    const double t = std::clamp(Dot(p - a, ab) / std::max(Dot(ab, ab), 1e-300), 0.0, 1.0);
    nearest = std::min(nearest, geometry::Distance(p, a + t * ab));
  }
  return Contains(p) ? -nearest : nearest;
}

bool ObstacleMap::EntersInterior(int v, Vec2 d) const {
  const Vec2 c = points_[v];
  const Vec2 e1 = points_[next_[v]] - c;  // along the outgoing edge
  const Vec2 e2 = points_[prev_[v]] - c;  // back along the incoming edge
  const double turn = Orient(points_[prev_[v]], c, points_[next_[v]]);
  // Interior lies counter-clockwise from e1 to e2 (interior is left of every edge).
  if (turn > 0.0) return Cross(e1, d) > 0.0 && Cross(d, e2) > 0.0;         // convex corner
  if (turn < 0.0) return !(Cross(e2, d) >= 0.0 && Cross(d, e1) >= 0.0);     // reflex corner
  return Cross(e1, d) > 0.0;                                                 // straight
}

bool ObstacleMap::EdgeBlocks(int e, Vec2 p, Vec2 q, int pv, int qv) const {
  const int f = next_[e];
  const Vec2 a = points_[e], b = points_[f];
  const double o1 = Orient(p, q, a), o2 = Orient(p, q, b);
  if ((o1 > 0.0 && o2 > 0.0) || (o1 < 0.0 && o2 < 0.0)) return false;
  const double o3 = Orient(a, b, p), o4 = Orient(a, b, q);
  if (((o1 > 0.0 && o2 < 0.0) || (o1 < 0.0 && o2 > 0.0)) &&
      ((o3 > 0.0 && o4 < 0.0) || (o3 < 0.0 && o4 > 0.0))) {
    return true;  // proper crossing
  }
  // Vertex a touches the segment (every vertex starts exactly one edge, so each is seen once).
  if (o1 == 0.0) {
    if (e == pv || a == p) {
      if (EntersInterior(e, q - p)) return true;
    } else if (e == qv || a == q) {
      if (EntersInterior(e, p - q)) return true;
    } else if (StrictlyBetween(p, q, a)) {
      if (EntersInterior(e, q - p) || EntersInterior(e, p - q)) return true;
    }
  }
  // An endpoint of the segment lies inside this edge: blocked if the segment leaves to the left.
  if (o3 == 0.0 && pv != e && pv != f && p != a && p != b && StrictlyBetween(a, b, p) && o4 > 0.0)
    return true;
  if (o4 == 0.0 && qv != e && qv != f && q != a && q != b && StrictlyBetween(a, b, q) && o3 > 0.0)
    return true;
  return false;
}

bool ObstacleMap::SegmentClearBruteForce(Vec2 p, Vec2 q, int pv, int qv) const {
  for (int e = 0, n = num_vertices(); e < n; ++e) {
    if (EdgeBlocks(e, p, q, pv, qv)) return false;
  }
  return true;
}

int ObstacleMap::FirstBlockingEdge(Vec2 p, Vec2 q, int pv, int qv) const {
  if (nx_ == 0) return -1;
  // Clip pq to the grid box (Liang-Barsky); outside it there are no edges.
  const Vec2 d = q - p;
  double t0 = 0.0, t1 = 1.0;
  const double box_min[2] = {origin_x_, origin_y_};
  const double box_max[2] = {origin_x_ + nx_ * cell_, origin_y_ + ny_ * cell_};
  const double start[2] = {p.x, p.y}, delta[2] = {d.x, d.y};
  for (int k = 0; k < 2; ++k) {
    if (delta[k] == 0.0) {
      if (start[k] < box_min[k] || start[k] > box_max[k]) return -1;
      continue;
    }
    double ta = (box_min[k] - start[k]) / delta[k], tb = (box_max[k] - start[k]) / delta[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return -1;
  }
  // Amanatides-Woo traversal of the cells the clipped segment passes through.
  const double gx = (p.x + t0 * d.x - origin_x_) * inv_cell_;
  const double gy = (p.y + t0 * d.y - origin_y_) * inv_cell_;
  const double ex = (p.x + t1 * d.x - origin_x_) * inv_cell_;
  const double ey = (p.y + t1 * d.y - origin_y_) * inv_cell_;
  int ix = std::clamp(static_cast<int>(std::floor(gx)), 0, nx_ - 1);
  int iy = std::clamp(static_cast<int>(std::floor(gy)), 0, ny_ - 1);
  const int end_x = std::clamp(static_cast<int>(std::floor(ex)), 0, nx_ - 1);
  const int end_y = std::clamp(static_cast<int>(std::floor(ey)), 0, ny_ - 1);
  const double dgx = ex - gx, dgy = ey - gy;
  const int step_x = dgx > 0 ? 1 : (dgx < 0 ? -1 : 0);
  const int step_y = dgy > 0 ? 1 : (dgy < 0 ? -1 : 0);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double t_delta_x = step_x ? 1.0 / std::abs(dgx) : kInf;
  const double t_delta_y = step_y ? 1.0 / std::abs(dgy) : kInf;
  double t_max_x = step_x > 0 ? (ix + 1 - gx) / dgx : (step_x < 0 ? (ix - gx) / dgx : kInf);
  double t_max_y = step_y > 0 ? (iy + 1 - gy) / dgy : (step_y < 0 ? (iy - gy) / dgy : kInf);
  for (int guard = nx_ + ny_ + 4; guard > 0; --guard) {
    const size_t c = static_cast<size_t>(iy) * nx_ + ix;
    for (int k = cell_start_[c], k_end = cell_start_[c + 1]; k < k_end; ++k) {
      // EdgeBlocks' first test, on the copied endpoints (the same arithmetic, so the same answer).
      const double o1 = Orient(p, q, cell_ends_[k].a), o2 = Orient(p, q, cell_ends_[k].b);
      if ((o1 > 0.0 && o2 > 0.0) || (o1 < 0.0 && o2 < 0.0)) continue;
      if (EdgeBlocks(cell_edges_[k], p, q, pv, qv)) return cell_edges_[k];
    }
    if (ix == end_x && iy == end_y) break;
    if (t_max_x < t_max_y) {
      ix += step_x;
      t_max_x += t_delta_x;
    } else {
      iy += step_y;
      t_max_y += t_delta_y;
    }
    if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) break;
  }
  return -1;
}

bool ObstacleMap::IsTangent(int v, Vec2 x) const {
  const Vec2 c = points_[v];
  const double s1 = Orient(x, c, points_[prev_[v]]);
  const double s2 = Orient(x, c, points_[next_[v]]);
  return !((s1 > 0.0 && s2 < 0.0) || (s1 < 0.0 && s2 > 0.0));
}

}  // namespace cairn::planning
