#include "cairn/planning/visibility_graph.h"

#include <gtest/gtest.h>

#include <limits>
#include <queue>
#include <random>

#include "cairn/planning/brute_force_planner.h"
#include "cairn/planning/path_planner.h"
#include "cairn/geometry/obstacle_growth.h"
#include "common/random_field.h"

namespace cairn::planning {
namespace {

using geometry::Ring;

struct Field {
  std::vector<Ring> craters;
  double radius;
  std::unique_ptr<PreparedWorld> world;
};

Field MakeField(uint32_t seed, int craters, double size) {
  Field f;
  f.craters = testing::RandomCraterField(seed, craters, size, 1.0, 0.12 * size);
  f.radius = 0.3 + 0.1 * (seed % 7);
  f.world = std::make_unique<PreparedWorld>(f.craters, geometry::GrowthOptions{f.radius, 0.02});
  return f;
}

Vec2 RandomFreePoint(std::mt19937& rng, const ObstacleMap& map, double size) {
  std::uniform_real_distribution<double> u(-2, size + 2);
  for (;;) {
    Vec2 p{u(rng), u(rng)};
    if (!map.Contains(p)) return p;
  }
}

// Shortest path through a 16-connected grid of free points, every grid edge checked against the
// obstacles: a feasible path, so the exact planner must never be longer.
double GridPathLength(const ObstacleMap& map, Vec2 start, Vec2 goal, double size, double h) {
  const int n = static_cast<int>((size + 8) / h) + 1;
  const double o = -4.0;
  auto id = [&](int i, int j) { return j * n + i; };
  auto pos = [&](int k) { return Vec2{o + (k % n) * h, o + (k / n) * h}; };
  const int s = n * n, t = n * n + 1;
  std::vector<double> dist(n * n + 2, std::numeric_limits<double>::infinity());
  std::vector<char> free(n * n);
  for (int k = 0; k < n * n; ++k) free[k] = !map.Contains(pos(k));
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  auto relax = [&](int v, double d) {
    if (d < dist[v]) {
      dist[v] = d;
      open.push({d, v});
    }
  };
  dist[s] = 0;
  open.push({0, s});
  const int moves[16][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1},  {1, -1}, {-1, 1}, {-1, -1},
                            {2, 1}, {2, -1}, {-2, 1}, {-2, -1}, {1, 2}, {1, -2}, {-1, 2}, {-1, -2}};
  while (!open.empty()) {
    auto [d, u] = open.top();
    open.pop();
    if (d > dist[u]) continue;
    if (u == t) return d;
    const Vec2 pu = u == s ? start : pos(u);
    if (u == s) {  // link start to nearby grid points
      const int ci = static_cast<int>((start.x - o) / h), cj = static_cast<int>((start.y - o) / h);
      for (int di = -2; di <= 3; ++di)
        for (int dj = -2; dj <= 3; ++dj) {
          const int i = ci + di, j = cj + dj;
          if (i < 0 || j < 0 || i >= n || j >= n || !free[id(i, j)]) continue;
          if (map.SegmentClear(start, pos(id(i, j))))
            relax(id(i, j), d + geometry::Distance(start, pos(id(i, j))));
        }
      continue;
    }
    if (geometry::Distance(pu, goal) < 3 * h && map.SegmentClear(pu, goal))
      relax(t, d + geometry::Distance(pu, goal));
    const int i = u % n, j = u / n;
    for (const auto& m : moves) {
      const int a = i + m[0], b = j + m[1];
      if (a < 0 || b < 0 || a >= n || b >= n || !free[id(a, b)]) continue;
      if (map.SegmentClear(pu, pos(id(a, b)))) relax(id(a, b), d + geometry::Distance(pu, pos(id(a, b))));
    }
  }
  return std::numeric_limits<double>::infinity();
}

void ExpectPathClear(const PathResult& r, const ObstacleMap& map, const std::vector<Ring>& craters,
                     double radius, Vec2 start, Vec2 goal) {
  ASSERT_GE(r.path.size(), 2u);
  EXPECT_EQ(r.path.front(), start);
  EXPECT_EQ(r.path.back(), goal);
  double length = 0;
  for (size_t i = 1; i < r.path.size(); ++i) {
    const Vec2 a = r.path[i - 1], b = r.path[i];
    length += geometry::Distance(a, b);
    EXPECT_TRUE(map.SegmentClearBruteForce(a, b)) << "segment " << i << " enters a grown obstacle";
    for (size_t c = 0; c < craters.size(); ++c) {
      const double d = geometry::SegmentDistanceToPolygon(craters[c], a, b);
      EXPECT_GE(d, radius - 1e-9) << "segment " << i << " passes " << geometry::FullPrecision(d)
                                  << " from crater " << c << ", robot_radius " << radius;
    }
  }
  EXPECT_NEAR(length, r.length, 1e-9 * std::max(1.0, length));
}

TEST(VisibilityGraphTest, MatchesBruteForceAndBeatsFineGridOnRandomFields) {
  int ok = 0, no_path = 0;
  for (uint32_t seed = 1; seed <= 12; ++seed) {
    const Field f = MakeField(seed, 6 + seed % 5, 30.0);
    const ObstacleMap& map = f.world->graph().map();
    const BruteForcePlanner brute(map);
    std::mt19937 rng(seed * 31);
    for (int q = 0; q < 5; ++q) {
      const Vec2 start = RandomFreePoint(rng, map, 30.0), goal = RandomFreePoint(rng, map, 30.0);
      const PathResult fast = f.world->Query(start, goal);
      const PathResult reference = brute.Query(start, goal);
      ASSERT_EQ(fast.status, reference.status) << "seed " << seed << " query " << q;
      if (fast.status != QueryStatus::kOk) {
        ++no_path;
        continue;
      }
      ++ok;
      EXPECT_NEAR(fast.length, reference.length, 1e-9 * reference.length)
          << "seed " << seed << " query " << q;
      ExpectPathClear(fast, map, f.craters, f.radius, start, goal);
      if (q < 2) {
        const double grid = GridPathLength(map, start, goal, 30.0, 0.5);
        EXPECT_LE(fast.length, grid + 1e-9) << "seed " << seed;
        if (std::isfinite(grid)) {
          EXPECT_LT(grid, 1.25 * fast.length + 2.0);
        }
      }
    }
  }
  EXPECT_GT(ok, 40);
  (void)no_path;
}

TEST(VisibilityGraphTest, LargerFieldsStayClearAndOptimal) {
  const Field f = MakeField(99, 40, 80.0);
  const ObstacleMap& map = f.world->graph().map();
  const BruteForcePlanner brute(map);
  std::mt19937 rng(4);
  for (int q = 0; q < 10; ++q) {
    const Vec2 start = RandomFreePoint(rng, map, 80.0), goal = RandomFreePoint(rng, map, 80.0);
    const PathResult fast = f.world->Query(start, goal);
    const PathResult reference = brute.Query(start, goal);
    ASSERT_EQ(fast.status, reference.status);
    if (fast.status != QueryStatus::kOk) continue;
    EXPECT_NEAR(fast.length, reference.length, 1e-9 * reference.length);
    ExpectPathClear(fast, map, f.craters, f.radius, start, goal);
  }
}

TEST(VisibilityGraphTest, ThreadCountDoesNotChangeTheGraph) {
  const auto craters = testing::RandomCraterField(8, 30, 60.0, 1.0, 6.0);
  const auto grown = geometry::GrowObstacles(craters, {0.5, 0.02});
  VisibilityGraph one(ObstacleMap(grown), {1});
  VisibilityGraph two(ObstacleMap(grown), {2});
  EXPECT_EQ(one.num_edges(), two.num_edges());
  auto a = one.Edges(), b = two.Edges();
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  EXPECT_EQ(a, b);
  EXPECT_GT(one.num_edges(), 50);
}

// Occlusion culling only skips walks whose answer one known edge already settles: the graph must
// be the same edge for edge, on fields of merged concave craters (holes included) and on the
// growth curves' 10-gon fields.
TEST(VisibilityGraphTest, OcclusionCullingKeepsEveryEdge) {
  std::vector<std::vector<geometry::PolygonWithHoles>> fields;
  for (uint32_t seed = 1; seed <= 6; ++seed)
    fields.push_back(geometry::GrowObstacles(
        testing::RandomCraterField(seed, 20 + 15 * seed, 12.0 * std::sqrt(20.0 + 15 * seed), 1.0, 6.0),
        {0.3 + 0.1 * seed, 0.02}));
  fields.push_back(geometry::UnionPolygons(testing::RandomCraterField(77, 300, 12.0 * std::sqrt(300.0), 1.0, 3.0, 10, 10)));
  for (size_t k = 0; k < fields.size(); ++k) {
    VisibilityGraphOptions plain;
    plain.occlusion_culling = false;
    const VisibilityGraph culled{ObstacleMap(fields[k])};
    const VisibilityGraph reference(ObstacleMap(fields[k]), plain);
    EXPECT_GT(reference.num_edges(), 100) << "field " << k;
    EXPECT_EQ(culled.Edges(), reference.Edges()) << "field " << k;
  }
}

// A build that passes its deadline keeps no partial graph (it could call a longer path the
// shortest): every query says TIMEOUT. A generous deadline changes nothing.
TEST(VisibilityGraphTest, ADeadlineInThePastGivesTimeoutAndAFarOneChangesNothing) {
  const auto craters = testing::RandomCraterField(8, 30, 60.0, 1.0, 6.0);
  const auto grown = geometry::GrowObstacles(craters, {0.5, 0.02});
  VisibilityGraphOptions late;
  late.deadline = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  VisibilityGraph timed_out(ObstacleMap(grown), late);
  EXPECT_FALSE(timed_out.complete());
  const PathResult r = timed_out.Query({-5, -5}, {65, 65});
  EXPECT_EQ(r.status, QueryStatus::kTimeout);
  EXPECT_NE(r.message.find("deadline"), std::string::npos) << r.message;
  EXPECT_TRUE(r.path.empty());

  VisibilityGraphOptions generous;
  generous.deadline = std::chrono::steady_clock::now() + std::chrono::hours(1);
  VisibilityGraph bounded(ObstacleMap(grown), generous);
  VisibilityGraph unbounded{ObstacleMap(grown)};
  EXPECT_TRUE(bounded.complete());
  EXPECT_EQ(bounded.Edges(), unbounded.Edges());
  EXPECT_EQ(bounded.Query({-5, -5}, {65, 65}).length, unbounded.Query({-5, -5}, {65, 65}).length);
}

TEST(PlanPathTest, GrowthPastTheDeadlineGivesTimeout) {
  const auto craters = testing::RandomCraterField(9, 200, 300.0, 1.0, 8.0);
  VisibilityGraphOptions late;
  late.deadline = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  PreparedWorld world(craters, {0.5, 0.02}, late);
  const PathResult r = world.Query({-5, -5}, {305, 305});
  EXPECT_EQ(r.status, QueryStatus::kTimeout);
  EXPECT_NE(r.message.find("not grown"), std::string::npos) << r.message;
  EXPECT_EQ(ToString(QueryStatus::kTimeout), "TIMEOUT");
  EXPECT_EQ(QueryStatusFromString("TIMEOUT"), QueryStatus::kTimeout);
}

// Length of the shortest path from p to g wrapping around a disc (c, r) on the side away from
// the smaller angle pcg (the crater corner sits in that smaller angle).
double AroundDisc(Vec2 p, Vec2 g, Vec2 c, double r) {
  const double dp = geometry::Distance(p, c), dg = geometry::Distance(g, c);
  const double angle = 2 * M_PI - std::acos(geometry::Dot(p - c, g - c) / (dp * dg));
  const double arc = angle - std::acos(r / dp) - std::acos(r / dg);
  return std::sqrt(dp * dp - r * r) + std::sqrt(dg * dg - r * r) + r * arc;
}

// The paper's test case shape: (0,0) -> (100,100) ft around a crater on the diagonal. The exact
// answer for a disc offset wraps the crater corner on an arc; the polygonal offset is slightly
// longer, by at most what the chord tolerance allows.
TEST(PlanPathTest, DetoursAroundACraterOnTheDiagonal) {
  const Ring crater = {{10, 10}, {20, 10}, {20, 20}, {10, 20}};
  const Vec2 goal{30.48, 30.48};
  const PathResult r = PlanPath({{0, 0}, goal, 1.0, 0.02}, {crater});
  ASSERT_EQ(r.status, QueryStatus::kOk) << r.message;
  EXPECT_GE(r.path.size(), 3u);
  const double exact = AroundDisc({0, 0}, goal, {20, 10}, 1.0);
  EXPECT_GE(r.length, exact - 1e-9);
  EXPECT_LE(r.length, exact + 0.05);
}

TEST(PlanPathTest, EveryStatusIsReachable) {
  const Ring square = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  EXPECT_EQ(PlanPath({{-5, 5}, {15, 5}, 1.0}, {square}).status, QueryStatus::kOk);
  EXPECT_EQ(PlanPath({{5, 5}, {15, 5}, 1.0}, {square}).status, QueryStatus::kStartInCollision);
  EXPECT_EQ(PlanPath({{10.5, 5}, {15, 5}, 1.0}, {square}).status, QueryStatus::kStartInCollision);
  EXPECT_EQ(PlanPath({{-5, 5}, {5, 5}, 1.0}, {square}).status, QueryStatus::kGoalInCollision);
  // A ring of four craters around the goal: unreachable.
  const std::vector<Ring> ring = {{{0, 0}, {10, 0}, {10, 1}, {0, 1}},
                                  {{9, 0}, {10, 0}, {10, 10}, {9, 10}},
                                  {{0, 9}, {10, 9}, {10, 10}, {0, 10}},
                                  {{0, 0}, {1, 0}, {1, 10}, {0, 10}}};
  const PathResult enclosed = PlanPath({{-5, 5}, {5, 5}, 0.5}, ring);
  EXPECT_EQ(enclosed.status, QueryStatus::kNoPath);
  EXPECT_FALSE(enclosed.message.empty());
  // Inside the ring to inside the ring is fine.
  EXPECT_EQ(PlanPath({{4, 4}, {6, 6}, 0.5}, ring).status, QueryStatus::kOk);
  // A gap narrower than the grown robot closes the ring.
  const std::vector<Ring> gap = {{{0, 0}, {4.8, 0}, {4.8, 10}, {0, 10}},
                                 {{5.2, 0}, {10, 0}, {10, 10}, {5.2, 10}}};
  EXPECT_EQ(PlanPath({{5, -5}, {5, 15}, 0.0}, gap).status, QueryStatus::kOk);
  const PathResult wide = PlanPath({{5, -5}, {5, 15}, 0.5}, gap);
  EXPECT_EQ(wide.status, QueryStatus::kOk);
  EXPECT_GT(wide.length, 20.0 + 1.0);  // must go around
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(PlanPath({{nan, 0}, {1, 1}, 1.0}, {square}).status, QueryStatus::kInvalidRequest);
  EXPECT_EQ(PlanPath({{0, 0}, {1, 1}, -1.0}, {square}).status, QueryStatus::kInvalidRequest);
  const Ring bowtie = {{0, 0}, {2, 2}, {2, 0}, {0, 2}};
  const PathResult bad = PlanPath({{-5, 5}, {15, 5}, 1.0}, {square, bowtie});
  EXPECT_EQ(bad.status, QueryStatus::kInvalidRequest);
  EXPECT_NE(bad.message.find("crater 1 is self-intersecting"), std::string::npos) << bad.message;
}

TEST(PlanPathTest, EmptyWorldIsAStraightLine) {
  const PathResult r = PlanPath({{0, 0}, {3, 4}, 1.0}, {});
  ASSERT_EQ(r.status, QueryStatus::kOk);
  EXPECT_DOUBLE_EQ(r.length, 5.0);
}

}  // namespace
}  // namespace cairn::planning
