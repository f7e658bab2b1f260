#pragma once
// Grown obstacles prepared for fast segment queries: boundary rings flattened into one vertex
// array (interior on the left of every edge) and a uniform grid over the edges.
#include <vector>

#include "cairn/geometry/polygon.h"

namespace cairn::planning {

using geometry::Vec2;

class ObstacleMap {
 public:
  /// `regions` must be disjoint (as produced by geometry::GrowObstacles), outer rings
  /// counter-clockwise and holes clockwise.
  explicit ObstacleMap(std::vector<geometry::PolygonWithHoles> regions);

  const std::vector<geometry::PolygonWithHoles>& regions() const { return regions_; }
  int num_vertices() const { return static_cast<int>(points_.size()); }
  Vec2 vertex(int i) const { return points_[i]; }
  int prev(int i) const { return prev_[i]; }
  int next(int i) const { return next_[i]; }

  /// A vertex where the obstacle's interior angle is < pi. Only these can be interior vertices of
  /// a shortest path (Lozano-Perez & Wesley, ref. [1] of 2A/1).
  bool IsConvex(int i) const;

  /// True if p lies strictly inside an obstacle; points on a boundary are free.
  bool Contains(Vec2 p) const;
  /// Signed distance from p to the nearest obstacle boundary: positive outside every obstacle,
  /// negative inside (OMPL's StateValidityChecker::clearance, which Planner Arena plots as
  /// "solution clearance"). Every edge, O(n).
  double Clearance(Vec2 p) const;

  /// True if the closed segment pq does not enter any obstacle's interior. Touching a vertex or
  /// running along an edge is allowed. `p_vertex`/`q_vertex` name the obstacle vertex that p/q
  /// is, or -1. Uses the grid; SegmentClearBruteForce tests every edge (the O(n) reference).
  bool SegmentClear(Vec2 p, Vec2 q, int p_vertex = -1, int q_vertex = -1) const {
    return FirstBlockingEdge(p, q, p_vertex, q_vertex) < 0;
  }
  /// SegmentClear's walk, naming the edge it stopped at (edge e runs from vertex e to next(e)),
  /// or -1 when the segment is clear.
  int FirstBlockingEdge(Vec2 p, Vec2 q, int p_vertex = -1, int q_vertex = -1) const;
  bool SegmentClearBruteForce(Vec2 p, Vec2 q, int p_vertex = -1, int q_vertex = -1) const;

  /// True if the line through vertex v and x keeps both neighbours of v on one side, i.e. a
  /// shortest path may turn at v towards x (the "bitangent" condition).
  bool IsTangent(int v, Vec2 x) const;

 private:
  bool EdgeBlocks(int edge, Vec2 p, Vec2 q, int p_vertex, int q_vertex) const;
  bool EntersInterior(int v, Vec2 direction) const;
  void BuildGrid();

  std::vector<geometry::PolygonWithHoles> regions_;
  std::vector<Vec2> points_;
  std::vector<int> prev_, next_;
  // Uniform grid over the edges (edge i runs from vertex i to next(i)), CSR layout.
  double origin_x_ = 0, origin_y_ = 0, cell_ = 1, inv_cell_ = 1;
  int nx_ = 0, ny_ = 0;
  std::vector<int> cell_start_, cell_edges_;
  // The endpoints of cell_edges_[k], copied beside it: most edges a segment meets in a cell lie
  // wholly on one side of it, and that test then reads one contiguous record instead of three
  // scattered ones (62 % of a 10,000-vertex graph build was that test).
  struct CellEdge {
    Vec2 a, b;
  };
  std::vector<CellEdge> cell_ends_;
};

}  // namespace cairn::planning
