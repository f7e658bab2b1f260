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
  ASSERT_EQ(exact.status, PathStatus::kOk) << exact.message;
  const double time_limit = cairn::testing::kUnderSanitizers ? 1.0 : 0.25;
  int solved = 0;
  for (const auto& name : SamplingPlannerNames()) {
    SCOPED_TRACE(name);
    SamplingPlannerOptions o;
    o.planner = name;
    o.time_limit = time_limit;
    o.seed = 7;
    const PathResult r = PlanWithOmpl(f.world.graph().map(), f.start, f.goal, o);
    ASSERT_TRUE(r.status == PathStatus::kOk || r.status == PathStatus::kTimeout) << r.message;
    if (r.status != PathStatus::kOk) continue;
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
  SamplingPlannerOptions o;
  o.planner = "RRTConnect";
  o.time_limit = 2.0;
  o.seed = 3;
  const PathResult raw = PlanWithOmpl(f.world.graph().map(), f.start, f.goal, o);
  o.simplify = true;
  const PathResult simple = PlanWithOmpl(f.world.graph().map(), f.start, f.goal, o);
  ASSERT_EQ(raw.status, PathStatus::kOk) << raw.message;
  ASSERT_EQ(simple.status, PathStatus::kOk) << simple.message;
  ExpectClear(f.world.graph().map(), simple.path);
  EXPECT_LE(simple.length, raw.length + 1e-9);
  EXPECT_GE(simple.length, f.world.Query(f.start, f.goal).length - 1e-9);
}

TEST(SamplingPlanner, TheSameSeedGivesTheSamePath) {
  Field f;
  SamplingPlannerOptions o;
  o.planner = "RRTConnect";
  o.time_limit = 2.0;
  o.seed = 11;
  const PathResult a = PlanWithOmpl(f.world.graph().map(), f.start, f.goal, o);
  const PathResult b = PlanWithOmpl(f.world.graph().map(), f.start, f.goal, o);
  ASSERT_EQ(a.status, PathStatus::kOk) << a.message;
  ASSERT_EQ(b.status, PathStatus::kOk) << b.message;
  EXPECT_EQ(a.path, b.path);
  o.seed = 12;
  const PathResult c = PlanWithOmpl(f.world.graph().map(), f.start, f.goal, o);
  ASSERT_EQ(c.status, PathStatus::kOk) << c.message;
  EXPECT_NE(a.path, c.path) << "another seed, another tree";
}

TEST(SamplingPlanner, BadInputGetsTheExactPlannersStatuses) {
  Field f;
  const ObstacleMap& map = f.world.graph().map();
  SamplingPlannerOptions o;
  o.planner = "RRTsharp";
  PathResult r = PlanWithOmpl(map, f.start, f.goal, o);
  EXPECT_EQ(r.status, PathStatus::kInvalidRequest);
  EXPECT_NE(r.message.find("unknown planner \"RRTsharp\"; known: visibility_graph, "), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("BITstar"), std::string::npos) << r.message;
  o.planner = "RRTConnect";
  o.time_limit = 0;
  EXPECT_EQ(PlanWithOmpl(map, f.start, f.goal, o).status, PathStatus::kInvalidRequest);
  o.time_limit = 0.5;
  // A goal ringed by a crater (a thick annulus): sampling cannot prove NO_PATH, so TIMEOUT.
  std::vector<geometry::Ring> ring_craters;
  for (int k = 0; k < 16; ++k) {  // the annulus as 16 overlapping quads
    const double a0 = 2 * M_PI * k / 16, a1 = 2 * M_PI * (k + 1.2) / 16;
    ring_craters.push_back({{20 + 3 * std::cos(a0), 20 + 3 * std::sin(a0)}, {20 + 6 * std::cos(a0), 20 + 6 * std::sin(a0)},
                            {20 + 6 * std::cos(a1), 20 + 6 * std::sin(a1)}, {20 + 3 * std::cos(a1), 20 + 3 * std::sin(a1)}});
  }
  PreparedWorld ringed(ring_craters, {0.5, 0.02});
  ASSERT_EQ(ringed.Query({0, 0}, {20, 20}).status, PathStatus::kNoPath);
  const Vec2 inside{24.5, 20};  // in the annulus
  ASSERT_TRUE(ringed.graph().map().Contains(inside));
  EXPECT_EQ(PlanWithOmpl(ringed.graph().map(), inside, {0, 0}, o).status, PathStatus::kStartInCollision);
  EXPECT_EQ(PlanWithOmpl(ringed.graph().map(), {0, 0}, inside, o).status, PathStatus::kGoalInCollision);
  o.time_limit = 0.2;
  r = PlanWithOmpl(ringed.graph().map(), {0, 0}, {20, 20}, o);
  EXPECT_EQ(r.status, PathStatus::kTimeout) << r.message;
  EXPECT_NE(r.message.find("no exact solution within 0.2 s"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace cairn::planning
