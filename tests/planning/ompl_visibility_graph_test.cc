// Cairn's planner inside OMPL (issue "Planner benchmarks", item 2): through OMPL's SimpleSetup it
// returns the visibility graph's shortest path exactly, its statuses are OMPL's, and OMPL's own
// ompl::tools::Benchmark runs it beside RRTConnect and logs it as geometric_VisibilityGraph.
#include "cairn/planning/ompl_visibility_graph.h"

#include "cairn/planning/ompl_setup.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>
#include <sstream>

#include "cairn/planning/path_planner.h"
#include "common/random_field.h"

namespace cairn::planning {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

struct Field {
  std::vector<geometry::Ring> craters = cairn::testing::RandomCraterField(12, 14, 40.0, 1.5, 4.0);
  PreparedWorld world{craters, geometry::GrowthOptions{0.6, 0.02}};
  Vec2 start{-2, -2}, goal{42, 42};
};

std::unique_ptr<og::SimpleSetup> MakeSetup(const ObstacleMap& map, Vec2 start, Vec2 goal) {
  ompl::msg::noOutputHandler();
  return MakeR2Setup(map, start, goal);  // Cairn's exact validity, as PlanWithOmpl plans
}

TEST(OmplVisibilityGraph, ThroughSimpleSetupItReturnsTheExactShortestPath) {
  Field f;
  const ObstacleMap& map = f.world.graph().map();
  const PathResult exact = f.world.Query(f.start, f.goal);
  ASSERT_EQ(exact.status, QueryStatus::kOk) << exact.message;
  auto ss = MakeSetup(map, f.start, f.goal);
  ss->setPlanner(std::make_shared<OmplVisibilityGraph>(ss->getSpaceInformation(), map));
  ASSERT_EQ(ss->solve(5.0), ob::PlannerStatus::EXACT_SOLUTION);
  const auto& path = ss->getSolutionPath();
  EXPECT_NEAR(path.length(), exact.length, 1e-9);
  ASSERT_EQ(path.getStateCount(), exact.path.size());
  for (size_t i = 0; i < exact.path.size(); ++i) {
    const auto* v = path.getState(i)->template as<ob::RealVectorStateSpace::StateType>();
    EXPECT_EQ(v->values[0], exact.path[i].x);
    EXPECT_EQ(v->values[1], exact.path[i].y);
  }
  EXPECT_TRUE(path.check()) << "OMPL's own validity checker agrees with every state";
  ob::PlannerData data(ss->getSpaceInformation());
  ss->getPlannerData(data);
  EXPECT_EQ(data.numVertices(), exact.path.size());
  EXPECT_EQ(data.numEdges(), exact.path.size() - 1);
}

TEST(OmplVisibilityGraph, StatusesAreOmplsOwn) {
  Field f;
  const ObstacleMap& map = f.world.graph().map();
  // A start inside the first grown crater (its centroid, which RandomCraterField makes interior).
  geometry::Vec2 inside{0, 0};
  for (const auto& p : f.craters[0]) inside = inside + (1.0 / f.craters[0].size()) * p;
  ASSERT_TRUE(map.Contains(inside));
  auto ss = MakeSetup(map, inside, f.goal);
  auto planner = std::make_shared<OmplVisibilityGraph>(ss->getSpaceInformation(), map);
  ss->setPlanner(planner);
  ss->setup();
  // SimpleSetup refuses an invalid start before planning; the planner says the same when asked.
  ob::PlannerTerminationCondition never = ob::plannerNonTerminatingCondition();
  EXPECT_EQ(planner->solve(never), ob::PlannerStatus::INVALID_START);
  auto ss2 = MakeSetup(map, f.start, inside);
  auto planner2 = std::make_shared<OmplVisibilityGraph>(ss2->getSpaceInformation(), map);
  ss2->setPlanner(planner2);
  ss2->setup();
  EXPECT_EQ(planner2->solve(never), ob::PlannerStatus::INVALID_GOAL);
  EXPECT_EQ(planner2->last_result().status, QueryStatus::kGoalInCollision);
}

TEST(OmplVisibilityGraph, OmplsBenchmarkRunsItBesideItsOwnPlanners) {
  Field f;
  const ObstacleMap& map = f.world.graph().map();
  auto ss = MakeSetup(map, f.start, f.goal);
  ompl::tools::Benchmark bench(*ss, "cairn_random_field");
  bench.addPlanner(std::make_shared<OmplVisibilityGraph>(ss->getSpaceInformation(), map));
  bench.addPlanner(std::make_shared<og::RRTConnect>(ss->getSpaceInformation()));
  ompl::tools::Benchmark::Request request(2.0, 1024.0, 3);
  request.displayProgress = false;
  request.saveConsoleOutput = false;  // no ompl_<host>_<time>.console in the working directory
  bench.benchmark(request);
  const std::string log = ::testing::TempDir() + "/ompl_vg_" + std::to_string(getpid()) + ".log";
  ASSERT_TRUE(bench.saveResultsToFile(log.c_str()));
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("geometric_VisibilityGraph"), std::string::npos) << text.str().substr(0, 2000);
  EXPECT_NE(text.str().find("geometric_RRTConnect"), std::string::npos);
  const auto& experiment = bench.getRecordedExperimentData();
  ASSERT_EQ(experiment.planners.size(), 2u);
  const auto& runs = experiment.planners[0].runs;
  ASSERT_EQ(runs.size(), 3u);
  const PathResult exact = f.world.Query(f.start, f.goal);
  // OMPL writes run properties with the stream's default 6 significant digits.
  const double digits = 1e-5 * exact.length;
  for (const auto& run : runs) {
    EXPECT_EQ(run.at("solved BOOLEAN"), "1");
    EXPECT_NEAR(std::stod(run.at("solution length REAL")), exact.length, digits);
  }
  for (const auto& run : experiment.planners[1].runs) {
    if (run.at("solved BOOLEAN") == "1") {
      EXPECT_GE(std::stod(run.at("solution length REAL")), exact.length - digits) << "RRTConnect beat the optimum";
    }
  }
  std::remove(log.c_str());
}

}  // namespace
}  // namespace cairn::planning
