#include "cairn/planning/obstacle_map.h"

#include <gtest/gtest.h>

#include <random>

#include "cairn/geometry/obstacle_growth.h"
#include "common/random_field.h"

namespace cairn::planning {
namespace {

ObstacleMap SquareMap() {
  return ObstacleMap({geometry::PolygonWithHoles{{{0, 0}, {2, 0}, {2, 2}, {0, 2}}, {}}});
}

TEST(ObstacleMapTest, ContainsIsStrictInterior) {
  const ObstacleMap map = SquareMap();
  EXPECT_TRUE(map.Contains({1, 1}));
  EXPECT_FALSE(map.Contains({3, 1}));
  EXPECT_FALSE(map.Contains({2, 1}));  // on the boundary: free
  EXPECT_FALSE(map.Contains({0, 0}));
}

TEST(ObstacleMapTest, GrazingAndAlongEdgesAreClearCrossingIsNot) {
  const ObstacleMap map = SquareMap();
  EXPECT_TRUE(map.SegmentClear({-1, -1}, {3, -1}));  // below
  EXPECT_TRUE(map.SegmentClear({-1, 0}, {3, 0}));    // along the bottom edge
  EXPECT_TRUE(map.SegmentClear({-1, 1}, {1, -1}));   // touches vertex (0,0) only
  EXPECT_FALSE(map.SegmentClear({-1, 1}, {3, 1}));   // straight through
  EXPECT_FALSE(map.SegmentClear({-1, -1}, {3, 3}));  // diagonal through two vertices
  EXPECT_FALSE(map.SegmentClear({0, 0}, {2, 2}, 0, 2));  // vertex to vertex through the inside
  EXPECT_TRUE(map.SegmentClear({0, 0}, {2, 0}, 0, 1));   // vertex to vertex along the edge
  EXPECT_FALSE(map.SegmentClear({1, 0}, {1, 1}));   // from the boundary into the interior
  EXPECT_TRUE(map.SegmentClear({1, 0}, {1, -1}));   // from the boundary outwards
}

TEST(ObstacleMapTest, ReflexVertexSectorTest) {
  // An L-shape: vertex (1,1) is reflex.
  const ObstacleMap map(
      {geometry::PolygonWithHoles{{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}, {}}});
  EXPECT_FALSE(map.IsConvex(3));
  EXPECT_TRUE(map.IsConvex(0));
  EXPECT_TRUE(map.SegmentClear({2, 2}, {1, 1}));  // into the notch, stopping at the corner
  EXPECT_FALSE(map.SegmentClear({2, 2}, {0.5, 0.5}));
  EXPECT_TRUE(map.SegmentClear({1, 1}, {2, 1}, 3, 2));  // along an edge from the reflex vertex
  EXPECT_TRUE(map.SegmentClear({3, -1}, {0, 2}) == false);
}

TEST(ObstacleMapTest, GridAgreesWithBruteForceOnRandomSegments) {
  const auto craters = testing::RandomCraterField(3, 25, 60.0, 1.0, 5.0);
  const ObstacleMap map(geometry::GrowObstacles(craters, {0.8, 0.02}));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-5, 65);
  std::uniform_int_distribution<int> uv(0, map.num_vertices() - 1);
  int clear = 0, blocked = 0;
  for (int i = 0; i < 20000; ++i) {
    Vec2 p{u(rng), u(rng)}, q{u(rng), u(rng)};
    int pv = -1, qv = -1;
    if (i % 3 == 0) p = map.vertex(pv = uv(rng));
    if (i % 5 == 0) q = map.vertex(qv = uv(rng));
    if (i % 7 == 0) q = p + Vec2{u(rng) * 0.01, 0.0};  // short ones
    const bool fast = map.SegmentClear(p, q, pv, qv);
    const bool reference = map.SegmentClearBruteForce(p, q, pv, qv);
    ASSERT_EQ(fast, reference) << geometry::FullPrecision(p) << " " << geometry::FullPrecision(q);
    (fast ? clear : blocked)++;
  }
  EXPECT_GT(clear, 1000);
  EXPECT_GT(blocked, 1000);
}

}  // namespace
}  // namespace cairn::planning
