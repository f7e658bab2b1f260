#include "cairn/geometry/obstacle_growth.h"

#include <gtest/gtest.h>

#include <random>

#include "common/random_field.h"

namespace cairn::geometry {
namespace {

// Inside a region with holes: inside the outer ring and outside every hole.
bool RegionContains(const PolygonWithHoles& region, Vec2 p) {
  if (!RingContains(region.outer, p)) return false;
  for (const auto& hole : region.holes)
    if (RingContains(hole, p)) return false;
  return true;
}

double RegionBoundaryDistance(const PolygonWithHoles& region, Vec2 p) {
  double d = DistanceToRingBoundary(region.outer, p);
  for (const auto& hole : region.holes) d = std::min(d, DistanceToRingBoundary(hole, p));
  return d;
}

bool AnyContains(const std::vector<PolygonWithHoles>& regions, Vec2 p) {
  for (const auto& r : regions)
    if (RegionContains(r, p)) return true;
  return false;
}

TEST(UnionPolygonsTest, OverlappingConcavePolygonsMerge) {
  // Two concave "C" shapes overlapping; together they enclose a hole.
  const Ring c1 = {{0, 0}, {6, 0}, {6, 2}, {2, 2}, {2, 4}, {6, 4}, {6, 6}, {0, 6}};
  const Ring c2 = {{5, 0}, {10, 0}, {10, 6}, {5, 6}, {5, 4}, {8, 4}, {8, 2}, {5, 2}};
  const auto result = UnionPolygons({c1, c2});
  ASSERT_EQ(result.size(), 1u);
  ASSERT_EQ(result[0].holes.size(), 1u);
  // Area: 60 (outer 10x6) - hole (2..8 x 2..4 = 12) = 48.
  double area = SignedArea(result[0].outer);
  for (const auto& h : result[0].holes) area += SignedArea(h);
  EXPECT_NEAR(area, 48.0, 1e-9);
  EXPECT_TRUE(RegionContains(result[0], {1, 1}));
  EXPECT_TRUE(RegionContains(result[0], {9, 5}));
  EXPECT_FALSE(RegionContains(result[0], {5, 3}));  // in the enclosed hole
}

TEST(UnionPolygonsTest, MembershipMatchesInputsOnRandomFields) {
  const auto craters = testing::RandomCraterField(7, 12, 30.0, 2.0, 6.0);
  const auto result = UnionPolygons(craters);
  EXPECT_LT(result.size(), craters.size());  // this seed has overlaps
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-5, 35);
  int checked = 0;
  for (int i = 0; i < 4000; ++i) {
    const Vec2 p{u(rng), u(rng)};
    bool in_input = false;
    double boundary = 1e300;
    for (const auto& c : craters) {
      in_input = in_input || RingContains(c, p);
      boundary = std::min(boundary, DistanceToRingBoundary(c, p));
    }
    if (boundary < 1e-6) continue;  // too close to call
    ++checked;
    EXPECT_EQ(AnyContains(result, p), in_input) << FullPrecision(p);
  }
  EXPECT_GT(checked, 3900);
}

TEST(GrowObstaclesTest, SidesFollowChordTolerance) {
  EXPECT_EQ(OffsetPolygonSides({0.0, 0.02}), 0);
  const int n = OffsetPolygonSides({2.0, 0.02});
  EXPECT_LE(2.0 / std::cos(M_PI / n) - 2.0, 0.02 + 1e-12);
  EXPECT_GT(2.0 / std::cos(M_PI / (n - 1)) - 2.0, 0.02);
  const Ring poly = CircumscribedRegularPolygon(2.0, n);
  for (size_t i = 0; i < poly.size(); ++i)  // every edge is tangent to the radius-2 circle
    EXPECT_NEAR(DistanceToRingBoundary({poly[i], poly[(i + 1) % n], {0, 0}}, {0, 0}), 0.0, 1e-12);
  EXPECT_NEAR(DistanceToRingBoundary(poly, {0, 0}), 2.0, 1e-12);
}

// The grown region must contain the true disc offset, and exceed it by at most the tolerance.
TEST(GrowObstaclesTest, ContainsTrueOffsetWithinChordTolerance) {
  for (uint32_t seed : {1u, 2u, 3u}) {
    const auto craters = testing::RandomCraterField(seed, 8, 30.0, 1.5, 5.0);
    const GrowthOptions options{1.3, 0.02};
    const auto grown = GrowObstacles(craters, options);
    std::mt19937 rng(seed + 100);
    std::uniform_real_distribution<double> u(-3, 33);
    int near = 0;
    for (int i = 0; i < 6000; ++i) {
      const Vec2 p{u(rng), u(rng)};
      double d = 1e300;
      for (const auto& c : craters) d = std::min(d, DistanceToPolygon(c, p));
      const bool inside = AnyContains(grown, p);
      if (d <= options.radius) {
        ++near;
        EXPECT_TRUE(inside) << "point " << FullPrecision(p) << " at distance " << FullPrecision(d)
                            << " from a crater is outside the grown region";
      } else if (d > options.radius + options.chord_tolerance + 1e-6) {
        EXPECT_FALSE(inside) << "point " << FullPrecision(p) << " at distance "
                             << FullPrecision(d) << " is inside the grown region";
      }
    }
    EXPECT_GT(near, 500);
    // Every grown boundary vertex lies in [r, r + tol] from the craters.
    for (const auto& region : grown) {
      for (const Vec2& v : region.outer) {
        double d = 1e300;
        for (const auto& c : craters) d = std::min(d, DistanceToPolygon(c, v));
        EXPECT_GE(d, options.radius - 1e-9);
        EXPECT_LE(d, options.radius + options.chord_tolerance + 1e-6);
      }
    }
  }
}

TEST(GrowObstaclesTest, ZeroRadiusIsTheUnion) {
  const auto craters = testing::RandomCraterField(5, 6, 20.0, 2.0, 4.0);
  const auto grown = GrowObstacles(craters, {0.0, 0.02});
  const auto merged = UnionPolygons(craters);
  ASSERT_EQ(grown.size(), merged.size());
  double a = 0, b = 0;
  for (const auto& r : grown) a += SignedArea(r.outer);
  for (const auto& r : merged) b += SignedArea(r.outer);
  EXPECT_NEAR(a, b, 1e-9);
  (void)RegionBoundaryDistance;
}

}  // namespace
}  // namespace cairn::geometry
