#include "cairn/planning/visibility_graph.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <queue>
#include <thread>

namespace cairn::planning {
namespace {

using geometry::Distance;

struct OpenEntry {
  double f;
  double g;
  int node;
  bool from_start_unverified;  // lazily checked start edge (LazyPRM-style)
  bool operator>(const OpenEntry& o) const { return f > o.f; }
};

// Monotone in the direction's angle, in [0, 4), one unit per quadrant, without atan2.
double PseudoAngle(Vec2 d) {
  if (d.y >= 0.0) return d.x >= 0.0 ? d.y / (d.x + d.y) : 1.0 - d.x / (d.y - d.x);
  return d.x < 0.0 ? 2.0 - d.y / (-d.x - d.y) : 3.0 + d.x / (d.x - d.y);
}

// The direction of pseudo-angle t with |x| + |y| = 1: linear in t within a quadrant.
Vec2 PseudoDirection(double t) {
  const int q = static_cast<int>(t) & 3;
  const double f = t - std::floor(t);
  switch (q) {
    case 0: return {1.0 - f, f};
    case 1: return {-f, 1.0 - f};
    case 2: return {f - 1.0, -f};
    default: return {f, f - 1.0};
  }
}

double OrientXY(double ax, double ay, double bx, double by, double cx, double cy) {
  return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);  // geometry::Orient, written out
}

bool Opposite(double s1, double s2) { return (s1 > 0.0 && s2 < 0.0) || (s1 < 0.0 && s2 > 0.0); }

// Appends to `candidates` (room for end - first) every j in [first, end) where node j is not at p
// and both tangency tests pass —
// ObstacleMap::IsTangent at p (neighbours a, b) towards q_j, and at q_j (neighbours qb_j, qa_j)
// towards p. About one pair in 25 passes, so this O(n) pass per row is most of a build's
// arithmetic: two pairs at a time in SSE2 with the scalar arithmetic lane by lane (the same IEEE
// results, so the same graph), written out because GCC does not vectorise double compares into
// byte masks.
void TangentCandidates(int first, int end, double px, double py, double ax, double ay, double bx, double by,
                       const double* __restrict qx, const double* __restrict qy, const double* __restrict qbx,
                       const double* __restrict qby, const double* __restrict qax, const double* __restrict qay,
                       int* __restrict candidates, int* count) {
  int j = first, k = 0;  // branch-free appends: which j pass is unpredictable
#if defined(__SSE2__)
  const __m128d vpx = _mm_set1_pd(px), vpy = _mm_set1_pd(py), vax = _mm_set1_pd(ax), vay = _mm_set1_pd(ay),
                vbx = _mm_set1_pd(bx), vby = _mm_set1_pd(by), zero = _mm_setzero_pd();
  auto opposite = [&](__m128d s1, __m128d s2) {
    return _mm_or_pd(_mm_and_pd(_mm_cmpgt_pd(s1, zero), _mm_cmplt_pd(s2, zero)),
                     _mm_and_pd(_mm_cmplt_pd(s1, zero), _mm_cmpgt_pd(s2, zero)));
  };
  for (; j + 1 < end; j += 2) {
    const __m128d x = _mm_loadu_pd(qx + j), y = _mm_loadu_pd(qy + j);
    const __m128d dx = _mm_sub_pd(vpx, x), dy = _mm_sub_pd(vpy, y);
    // OrientXY(q, p, a) and OrientXY(q, p, b)
    const __m128d s1 = _mm_sub_pd(_mm_mul_pd(dx, _mm_sub_pd(vay, y)), _mm_mul_pd(dy, _mm_sub_pd(vax, x)));
    const __m128d s2 = _mm_sub_pd(_mm_mul_pd(dx, _mm_sub_pd(vby, y)), _mm_mul_pd(dy, _mm_sub_pd(vbx, x)));
    // OrientXY(p, q, qb) and OrientXY(p, q, qa)
    const __m128d ex = _mm_sub_pd(x, vpx), ey = _mm_sub_pd(y, vpy);
    const __m128d s3 = _mm_sub_pd(_mm_mul_pd(ex, _mm_sub_pd(_mm_loadu_pd(qby + j), vpy)),
                                  _mm_mul_pd(ey, _mm_sub_pd(_mm_loadu_pd(qbx + j), vpx)));
    const __m128d s4 = _mm_sub_pd(_mm_mul_pd(ex, _mm_sub_pd(_mm_loadu_pd(qay + j), vpy)),
                                  _mm_mul_pd(ey, _mm_sub_pd(_mm_loadu_pd(qax + j), vpx)));
    const __m128d same = _mm_and_pd(_mm_cmpeq_pd(x, vpx), _mm_cmpeq_pd(y, vpy));
    const int refused = _mm_movemask_pd(_mm_or_pd(_mm_or_pd(opposite(s1, s2), opposite(s3, s4)), same));
    candidates[k] = j;
    k += !(refused & 1);
    candidates[k] = j + 1;
    k += !(refused & 2);
  }
#endif
  for (; j < end; ++j) {
    const bool refused = (px == qx[j] && py == qy[j]) ||
                         Opposite(OrientXY(qx[j], qy[j], px, py, ax, ay), OrientXY(qx[j], qy[j], px, py, bx, by)) ||
                         Opposite(OrientXY(px, py, qx[j], qy[j], qbx[j], qby[j]),
                                  OrientXY(px, py, qx[j], qy[j], qax[j], qay[j]));
    candidates[k] = j;
    k += !refused;
  }
  *count = k;
}

// One graph row's occlusion buffer: the directions around the row's vertex p in kBins pseudo-angle
// bins, each with the L1 distance from p beyond which one known obstacle edge crosses every ray
// of the bin, and that edge. A candidate farther than its bin's depth is blocked by that edge
// alone, which Blocked confirms with the predicate SegmentClear uses (a proper crossing), so the
// graph is the same; only the grid walk is saved. Edges are learnt from the walks that do run.
class OcclusionBuffer {
 public:
  static constexpr int kBins = 2048;  // a multiple of 4: no bin straddles a quadrant

  OcclusionBuffer() : depth_(kBins), edge_(kBins) {
    for (int m = 0; m <= kBins; ++m) boundary_[m] = PseudoDirection(4.0 * m / kBins);
  }

  void Reset(Vec2 p) {
    p_ = p;
    std::fill(depth_.begin(), depth_.end(), std::numeric_limits<double>::infinity());
  }

  // True when the segment from p to q properly crosses the edge that shades q's bin: the first
  // test of ObstacleMap::EdgeBlocks with the same arithmetic, so SegmentClear would say false.
  // False says nothing.
  bool Blocked(Vec2 q) const {
    const Vec2 d = q - p_;
    const int bin = std::min(static_cast<int>(PseudoAngle(d) * (kBins / 4.0)), kBins - 1);
    if (!(std::abs(d.x) + std::abs(d.y) > depth_[bin])) return false;
    const Vec2 a = edge_[bin].a, b = edge_[bin].b;
    const double o1 = geometry::Orient(p_, q, a), o2 = geometry::Orient(p_, q, b);
    const double o3 = geometry::Orient(a, b, p_), o4 = geometry::Orient(a, b, q);
    return Opposite(o1, o2) && Opposite(o3, o4);
  }

  // Adds edge e (a to b) and the edges of its ring on either side that face p as well: an
  // obstacle that blocked one segment shades a whole angular interval.
  void AddObstacleAround(const ObstacleMap& map, int e) {
    constexpr int kMaxEdgesPerSide = 32;
    if (!AddEdge(map, e)) return;
    for (int f = map.next(e), k = 0; f != e && k < kMaxEdgesPerSide && AddEdge(map, f); ++k)
      f = map.next(f);
    for (int f = map.prev(e), k = 0; f != e && k < kMaxEdgesPerSide && AddEdge(map, f); ++k)
      f = map.prev(f);
  }

 private:
  // False when the edge does not face p (p on its interior side or its line).
  bool AddEdge(const ObstacleMap& map, int e) {
    const Vec2 a = map.vertex(e), b = map.vertex(map.next(e));
    if (!(geometry::Orient(a, b, p_) < 0.0)) return false;
    // Facing p, the edge runs clockwise as seen from p: its directions span [angle(b), angle(a)].
    const double scale = kBins / 4.0;
    const double lo = PseudoAngle(b - p_) * scale;
    double hi = PseudoAngle(a - p_) * scale;
    if (hi < lo) hi += kBins;
    const int first = static_cast<int>(std::ceil(lo)), last = static_cast<int>(std::floor(hi)) - 1;
    if (last < first) return true;
    // The ray p + s u meets the edge's line at s = cross(a - p, ab) / cross(u, ab); within a bin
    // u is linear in the pseudo-angle, so s is monotone and its bound is at a boundary ray.
    const Vec2 ab = b - a;
    const double num = geometry::Cross(a - p_, ab);
    auto hit = [&](int m) { return num / geometry::Cross(boundary_[m % kBins], ab); };
    double s_lo = hit(first);
    for (int k = first; k <= last; ++k) {
      const double s_hi = hit(k + 1);
      const double bound = std::max(s_lo, s_hi);
      const int bin = k % kBins;
      if (bound > 0.0 && bound < depth_[bin]) {  // NaN and rounding-negative hits never shade
        depth_[bin] = bound;
        edge_[bin] = {a, b};
      }
      s_lo = s_hi;
    }
    return true;
  }

  Vec2 p_{0.0, 0.0};
  Vec2 boundary_[kBins + 1];
  std::vector<double> depth_;
  struct Segment {
    Vec2 a, b;
  };
  std::vector<Segment> edge_;  // the shading edge's endpoints, copied: no lookups to test it
};

}  // namespace

VisibilityGraph::VisibilityGraph(ObstacleMap map, VisibilityGraphOptions options)
    : map_(std::move(map)) {
  for (int v = 0; v < map_.num_vertices(); ++v) {
    if (map_.IsConvex(v)) nodes_.push_back(v);
  }
  const int n = num_nodes();
  int threads = options.threads > 0 ? options.threads
                                    : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::clamp(threads, 1, std::max(1, n / 64 + 1));

  // Each worker takes rows i = w, w + T, ... and tests pairs (i, j > i); results are merged.
  std::vector<std::vector<std::pair<int, int>>> found(threads);
  const bool has_deadline = options.deadline != std::chrono::steady_clock::time_point::max() || options.cancel;
  auto past = [&] {
    return (options.cancel && options.cancel->load(std::memory_order_relaxed)) ||
           std::chrono::steady_clock::now() > options.deadline;
  };
  std::atomic<bool> late{has_deadline && past()};
  std::atomic<int> rows{0};
  // Every node's point and its two neighbours' points, in node order and one array per
  // coordinate: TangentCandidates streams through them two at a time.
  std::vector<double> x(n), y(n), before_x(n), before_y(n), after_x(n), after_y(n);
  for (int i = 0; i < n; ++i) {
    const Vec2 p = map_.vertex(nodes_[i]), b = map_.vertex(map_.prev(nodes_[i])),
               a = map_.vertex(map_.next(nodes_[i]));
    x[i] = p.x, y[i] = p.y, before_x[i] = b.x, before_y[i] = b.y, after_x[i] = a.x, after_y[i] = a.y;
  }
  auto work = [&](int w) {
    auto& out = found[w];
    std::vector<int> candidates(n);
    std::unique_ptr<OcclusionBuffer> occlusion;
    if (options.occlusion_culling) occlusion = std::make_unique<OcclusionBuffer>();
    for (int i = w; i < n; i += threads) {
      if (has_deadline && (late.load(std::memory_order_relaxed) || past())) {
        late = true;
        return;
      }
      rows.fetch_add(1, std::memory_order_relaxed);
      const int vi = nodes_[i];
      const Vec2 pi{x[i], y[i]};
      const double px = x[i], py = y[i], ax = before_x[i], ay = before_y[i], bx = after_x[i], by = after_y[i];
      // The tangency of every candidate first, then the segment test at the survivors.
      int count = 0;
      TangentCandidates(i + 1, n, px, py, ax, ay, bx, by, x.data(), y.data(), before_x.data(), before_y.data(),
                        after_x.data(), after_y.data(), candidates.data(), &count);
      if (occlusion) occlusion->Reset(pi);
      for (int k = 0; k < count; ++k) {
        const int j = candidates[k];
        const Vec2 q{x[j], y[j]};
        if (occlusion && occlusion->Blocked(q)) continue;
        const int blocker = map_.FirstBlockingEdge(pi, q, vi, nodes_[j]);
        if (blocker < 0) {
          out.emplace_back(i, j);
        } else if (occlusion) {
          occlusion->AddObstacleAround(map_, blocker);
        }
      }
    }
  };
  std::vector<std::thread> pool;
  if (!late) {
    for (int w = 1; w < threads; ++w) pool.emplace_back(work, w);
    work(0);
  }
  for (auto& t : pool) t.join();
  rows_done_ = rows.load();
  if (late) {
    complete_ = false;  // a partial graph could return a longer path as "shortest": keep none
    return;
  }

  std::vector<int> degree(n + 1, 0);
  for (const auto& list : found)
    for (const auto& [i, j] : list) {
      ++degree[i + 1];
      ++degree[j + 1];
    }
  for (int k = 0; k < n; ++k) degree[k + 1] += degree[k];
  adjacency_start_ = degree;
  adjacency_.assign(degree.back(), -1);
  weights_.assign(degree.back(), 0.0);
  std::vector<int> fill(degree.begin(), degree.end() - 1);
  for (const auto& list : found)
    for (const auto& [i, j] : list) {
      const double w = Distance(map_.vertex(nodes_[i]), map_.vertex(nodes_[j]));
      adjacency_[fill[i]] = j;
      weights_[fill[i]++] = w;
      adjacency_[fill[j]] = i;
      weights_[fill[j]++] = w;
    }
}

std::vector<std::pair<int, int>> VisibilityGraph::Edges() const {
  std::vector<std::pair<int, int>> edges;
  for (int i = 0; i < num_nodes(); ++i)
    for (int k = adjacency_start_[i]; k < adjacency_start_[i + 1]; ++k)
      if (adjacency_[k] > i) edges.emplace_back(nodes_[i], nodes_[adjacency_[k]]);
  return edges;
}

std::optional<PathResult> CheckEndpoints(const ObstacleMap& map, Vec2 start, Vec2 goal) {
  PathResult result;
  if (!geometry::IsFinite(start) || !geometry::IsFinite(goal)) {
    result.status = QueryStatus::kInvalidRequest;
    result.message = "start and goal must be finite: start " + geometry::FullPrecision(start) +
                     ", goal " + geometry::FullPrecision(goal);
    return result;
  }
  if (map.Contains(start)) {
    result.status = QueryStatus::kStartInCollision;
    result.message = "start " + geometry::FullPrecision(start) + " lies inside a grown obstacle";
    return result;
  }
  if (map.Contains(goal)) {
    result.status = QueryStatus::kGoalInCollision;
    result.message = "goal " + geometry::FullPrecision(goal) + " lies inside a grown obstacle";
    return result;
  }
  return std::nullopt;
}

PathResult VisibilityGraph::Query(Vec2 start, Vec2 goal) const {
  PathResult result;
  if (!complete_) {
    result.status = QueryStatus::kTimeout;
    result.message =
        num_nodes() == 0 && rows_done_ == 0
            ? std::string("the craters were not grown (CGAL Minkowski sums) before the deadline")
            : "the visibility graph of " + std::to_string(num_nodes()) +
                  " convex grown-obstacle vertices was not built before the deadline (" +
                  std::to_string(rows_done_) + " of " + std::to_string(num_nodes()) + " rows)";
    result.message += "; give a larger deadline_ms, or fewer or coarser craters";
    return result;
  }
  if (auto refused = CheckEndpoints(map_, start, goal)) return *refused;
  if (map_.SegmentClear(start, goal)) {
    result.status = QueryStatus::kOk;
    result.message = "goal directly visible from start";
    result.path = {start, goal};
    result.length = Distance(start, goal);
    return result;
  }

  const int n = num_nodes();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr int kFromStart = -1;
  std::vector<double> g(n, kInf);
  std::vector<int> parent(n, kFromStart);
  std::vector<char> closed(n, 0);
  std::priority_queue<OpenEntry, std::vector<OpenEntry>, std::greater<OpenEntry>> open;
  auto h = [&](int k) { return Distance(map_.vertex(nodes_[k]), goal); };

  // Start edges are evaluated lazily: pushed with their optimistic cost and checked for
  // visibility only when popped. Most are never popped, so a query costs far less than n rays.
  for (int k = 0; k < n; ++k) {
    const Vec2 p = map_.vertex(nodes_[k]);
    if (p == start || !map_.IsTangent(nodes_[k], start)) continue;
    const double d = Distance(start, p);
    open.push({d + h(k), d, k, true});
  }
  while (!open.empty()) {
    const OpenEntry top = open.top();
    open.pop();
    const int k = top.node;
    if (closed[k] || top.g > g[k]) continue;
    const int vk = nodes_[k];
    const Vec2 pk = map_.vertex(vk);
    if (top.from_start_unverified) {
      if (!map_.SegmentClear(start, pk, -1, vk)) continue;
      g[k] = top.g;
      parent[k] = kFromStart;
    }
    closed[k] = 1;
    ++result.expanded_nodes;
    // The paper's stopping rule: the goal is reachable from here by a straight segment.
    if (map_.IsTangent(vk, goal) && map_.SegmentClear(pk, goal, vk, -1)) {
      std::vector<Vec2> reversed = {goal};
      for (int c = k; c != kFromStart; c = parent[c]) reversed.push_back(map_.vertex(nodes_[c]));
      reversed.push_back(start);
      result.path.assign(reversed.rbegin(), reversed.rend());
      result.length = g[k] + Distance(pk, goal);
      result.status = QueryStatus::kOk;
      result.message = "shortest path found";
      return result;
    }
    for (int e = adjacency_start_[k]; e < adjacency_start_[k + 1]; ++e) {
      const int m = adjacency_[e];
      if (closed[m]) continue;
      // A path that turns at k must wrap around k's obstacle: both edges tangent at k.
      const double ng = g[k] + weights_[e];
      if (ng < g[m]) {
        g[m] = ng;
        parent[m] = k;
        open.push({ng + h(m), ng, m, false});
      }
    }
  }
  result.status = QueryStatus::kNoPath;
  result.message = "goal " + geometry::FullPrecision(goal) + " is not reachable from start " +
                   geometry::FullPrecision(start) + ": they are separated by grown obstacles";
  return result;
}

}  // namespace cairn::planning
