// OMPL backend (issue "Planner benchmarks", item 1): every named planner on the grown obstacles of
// a seeded crater field with exact validity — each path it returns keeps clear of every grown
// obstacle (checked edge by edge, brute force) and is never shorter than the visibility graph's
// optimum; RRTConnect runs reproduce for a seed; bad input gets the statuses the exact planner uses.
#include "cairn/planning/sampling_planner.h"

#include <gtest/gtest.h>

#include "cairn/planning/path_planner.h"
#include "common/random_field.h"
#include "common/sanitizers.h"

namespace cairn::planning {
namespace {

// RRTConnect for 2 s with `seed`: solves every Field.
SamplingPlannerOptions RrtConnect(unsigned seed) {
  SamplingPlannerOptions o;
  o.planner = "RRTConnect";
  o.time_limit = 2.0;
  o.seed = seed;
  return o;
}

struct Field {
  std::vector<geometry::Ring> craters = cairn::testing::RandomCraterField(12, 14, 40.0, 1.5, 4.0);
  PreparedWorld world{craters, geometry::GrowthOptions{0.6, 0.02}};
  Vec2 start{-2, -2}, goal{42, 42};
};

void ExpectClear(const ObstacleMap& map, const std::vector<Vec2>& path) {
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    EXPECT_FALSE(map.Contains(path[i])) << "waypoint " << i << " " << geometry::FullPrecision(path[i]);
    EXPECT_TRUE(map.SegmentClearBruteForce(path[i], path[i + 1]))
        << "segment " << i << ": " << geometry::FullPrecision(path[i]) << " -> " << geometry::FullPrecision(path[i + 1]);
  }
}

TEST(SamplingPlanner, EveryPlannerGivesAClearPathNoShorterThanTheOptimum) {
  Field f;
  const PathResult exact = f.world.Query(f.start, f.goal);
  ASSERT_EQ(exact.status, QueryStatus::kOk) << exact.message;
  const double time_limit = cairn::testing::kUnderSanitizers ? 1.0 : 0.25;
  int solved = 0;
  for (const auto& name : SamplingPlannerNames()) {
    SCOPED_TRACE(name);
    SamplingPlannerOptions o;
    o.planner = name;
    o.time_limit = time_limit;
    o.seed = 7;
    const PathResult r = PlanWithOmpl(f.world.graph().map(), f.start, f.goal, o);
    ASSERT_TRUE(r.status == QueryStatus::kOk || r.status == QueryStatus::kTimeout) << r.message;
    if (r.status != QueryStatus::kOk) continue;
    ++solved;
    ASSERT_GE(r.path.size(), 2u);
    EXPECT_EQ(r.path.front(), f.start);
    EXPECT_EQ(r.path.back(), f.goal);
    ExpectClear(f.world.graph().map(), r.path);
    EXPECT_GE(r.length, exact.length - 1e-9) << "shorter than the provably shortest path";
    EXPECT_LT(r.length, 3 * exact.length);
  }
  EXPECT_GE(solved, static_cast<int>(SamplingPlannerNames().size()) - 2) << "an easy field: nearly all solve it";
}

TEST(SamplingPlanner, SimplifiedPathsStayClearAndGetShorter) {
  Field f;
  SamplingPlannerOptions o = RrtConnect(3);
  const PathResult raw = PlanWithOmpl(f.world.graph().map(), f.start, f.goal, o);
  o.simplify = true;
  const PathResult simple = PlanWithOmpl(f.world.graph().map(), f.start, f.goal, o);
  ASSERT_EQ(raw.status, QueryStatus::kOk) << raw.message;
  ASSERT_EQ(simple.status, QueryStatus::kOk) << simple.message;
  ExpectClear(f.world.graph().map(), simple.path);
  EXPECT_LE(simple.length, raw.length + 1e-9);
  EXPECT_GE(simple.length, f.world.Query(f.start, f.goal).length - 1e-9);
}

TEST(SamplingPlanner, TheSameSeedGivesTheSamePath) {
  Field f;
  SamplingPlannerOptions o = RrtConnect(11);
  const PathResult a = PlanWithOmpl(f.world.graph().map(), f.start, f.goal, o);
  const PathResult b = PlanWithOmpl(f.world.graph().map(), f.start, f.goal, o);
  ASSERT_EQ(a.status, QueryStatus::kOk) << a.message;
  ASSERT_EQ(b.status, QueryStatus::kOk) << b.message;
  EXPECT_EQ(a.path, b.path);
  o.seed = 12;
  const PathResult c = PlanWithOmpl(f.world.graph().map(), f.start, f.goal, o);
  ASSERT_EQ(c.status, QueryStatus::kOk) << c.message;
  EXPECT_NE(a.path, c.path) << "another seed, another tree";
}

TEST(SamplingPlanner, BadInputGetsTheExactPlannersStatuses) {
  Field f;
  const ObstacleMap& map = f.world.graph().map();
  SamplingPlannerOptions o;
  o.planner = "RRTsharp";
  PathResult r = PlanWithOmpl(map, f.start, f.goal, o);
  EXPECT_EQ(r.status, QueryStatus::kInvalidRequest);
  EXPECT_NE(r.message.find("unknown planner \"RRTsharp\"; known: visibility_graph, "), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("BITstar"), std::string::npos) << r.message;
  o.planner = "RRTConnect";
  o.time_limit = 0;
  EXPECT_EQ(PlanWithOmpl(map, f.start, f.goal, o).status, QueryStatus::kInvalidRequest);
  o.time_limit = 0.5;
  // A goal ringed by a crater (a thick annulus): sampling cannot prove NO_PATH, so TIMEOUT.
  std::vector<geometry::Ring> ring_craters;
  for (int k = 0; k < 16; ++k) {  // the annulus as 16 overlapping quads
    const double a0 = 2 * M_PI * k / 16, a1 = 2 * M_PI * (k + 1.2) / 16;
    ring_craters.push_back({{20 + 3 * std::cos(a0), 20 + 3 * std::sin(a0)}, {20 + 6 * std::cos(a0), 20 + 6 * std::sin(a0)},
                            {20 + 6 * std::cos(a1), 20 + 6 * std::sin(a1)}, {20 + 3 * std::cos(a1), 20 + 3 * std::sin(a1)}});
  }
  PreparedWorld ringed(ring_craters, {0.5, 0.02});
  ASSERT_EQ(ringed.Query({0, 0}, {20, 20}).status, QueryStatus::kNoPath);
  const Vec2 inside{24.5, 20};  // in the annulus
  ASSERT_TRUE(ringed.graph().map().Contains(inside));
  EXPECT_EQ(PlanWithOmpl(ringed.graph().map(), inside, {0, 0}, o).status, QueryStatus::kStartInCollision);
  EXPECT_EQ(PlanWithOmpl(ringed.graph().map(), {0, 0}, inside, o).status, QueryStatus::kGoalInCollision);
  o.time_limit = 0.2;
  r = PlanWithOmpl(ringed.graph().map(), {0, 0}, {20, 20}, o);
  EXPECT_EQ(r.status, QueryStatus::kTimeout) << r.message;
  EXPECT_NE(r.message.find("no exact solution within 0.2 s"), std::string::npos) << r.message;
}

// Curvature-limited paths (issue "Planner benchmarks", item 3): Dubins and Reeds-Shepp paths come
// back as dense polylines of the curve whose turning is never tighter than the turning radius,
// that keep the robot radius from every crater (obstacles grown by radius + 2 chord tolerances),
// and that are never shorter than the R² optimum among the same obstacles.
TEST(SamplingPlanner, CurvedPathsRespectTheTurningRadiusAndTheClearance) {
  const std::vector<geometry::Ring> craters = cairn::testing::RandomCraterField(21, 8, 40.0, 1.5, 4.0);
  const double radius = 0.6, turning = 3.0;
  PreparedWorld world{craters, geometry::GrowthOptions{radius + 2 * 0.02, 0.02}};
  const Vec2 start{-3, -3}, goal{44, 44};
  const PathResult exact = world.Query(start, goal);
  ASSERT_EQ(exact.status, QueryStatus::kOk) << exact.message;
  for (const std::string space : {"dubins", "reeds_shepp"}) {
    SCOPED_TRACE(space);
    SamplingPlannerOptions o;
    o.planner = "RRTstar";
    o.time_limit = cairn::testing::kUnderSanitizers ? 3.0 : 1.0;
    o.seed = 3;
    o.state_space = space;
    o.turning_radius = turning;
    o.start_yaw = M_PI / 4, o.goal_yaw = M_PI / 4;
    PathResult r = PlanWithOmpl(world.graph().map(), start, goal, o);
    if (r.status != QueryStatus::kOk) {
      // The curve's properties are tested, not the planner's speed: on a loaded machine (ctest -j3)
      // RRT* may have no exact solution within its limit yet. One longer try.
      o.time_limit *= 10;
      r = PlanWithOmpl(world.graph().map(), start, goal, o);
    }
    ASSERT_EQ(r.status, QueryStatus::kOk) << r.message;
    ASSERT_GE(r.path.size(), 10u) << "a dense polyline of the curve";
    EXPECT_LT(geometry::Distance(r.path.front(), start), 1e-9);
    EXPECT_LT(geometry::Distance(r.path.back(), goal), 1e-9);
    EXPECT_GE(r.length, exact.length - 1e-9) << "shorter than the R2 optimum";
    double clearance = 1e300, polyline = 0;
    for (size_t i = 1; i < r.path.size(); ++i) {
      polyline += geometry::Distance(r.path[i - 1], r.path[i]);
      for (const auto& c : craters) clearance = std::min(clearance, geometry::SegmentDistanceToPolygon(c, r.path[i - 1], r.path[i]));
    }
    EXPECT_GE(clearance, radius - 1e-6);
    EXPECT_LE(polyline, r.length + 1e-6) << "chords are never longer than the curve";
    // Curvature of the circle through three consecutive points (Menger): never above 1/turning,
    // up to the discretisation (points 0.02 m off the curve, about 0.7 m apart).
    double max_curvature = 0;
    for (size_t i = 1; i + 1 < r.path.size(); ++i) {
      const Vec2 a = r.path[i - 1], b = r.path[i], c = r.path[i + 1];
      const double ab = geometry::Distance(a, b), bc = geometry::Distance(b, c), ca = geometry::Distance(c, a);
      if (ab < 0.2 || bc < 0.2) continue;  // points too close to tell
      // A Reeds-Shepp cusp (the vehicle reverses at b): not a turn. Which triples straddle a cusp
      // depends on the path RRT* found in its time budget, so this is checked, not assumed.
      if ((b.x - a.x) * (c.x - b.x) + (b.y - a.y) * (c.y - b.y) <= 0) continue;
      max_curvature = std::max(max_curvature, 2 * std::abs(geometry::Orient(a, b, c)) / (ab * bc * ca));
    }
    EXPECT_LE(max_curvature, 1.0 / turning * 1.05) << "tighter than the turning radius";
    EXPECT_GT(max_curvature, 1.0 / turning * 0.5) << "the path does turn somewhere";
  }
  SamplingPlannerOptions bad;
  bad.state_space = "dubins";  // no turning radius
  EXPECT_EQ(PlanWithOmpl(world.graph().map(), start, goal, bad).status, QueryStatus::kInvalidRequest);
  bad.state_space = "bicycle";
  bad.turning_radius = 1;
  const PathResult named = PlanWithOmpl(world.graph().map(), start, goal, bad);
  EXPECT_NE(named.message.find("reeds_shepp"), std::string::npos) << named.message;
}

}  // namespace
}  // namespace cairn::planning
