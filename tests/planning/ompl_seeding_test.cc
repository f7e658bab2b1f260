// OmplSeeding (issue 34, "no process-wide lock serialises planning"): plans run side by side, and
// a seed still gives the plan it gives alone while other plans run and other seedings reseed
// OMPL's process-wide seed generator as fast as they can.
#include "cairn/planning/ompl_seeding.h"

#include <gtest/gtest.h>
#include <ompl/util/RandomNumbers.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <thread>

#include "cairn/planning/arm_motion_planner.h"
#include "cairn/planning/path_planner.h"
#include "cairn/planning/sampling_planner.h"
#include "common/random_field.h"
#include "common/sanitizers.h"

namespace cairn::planning {
namespace {

struct Field {
  std::vector<geometry::Ring> craters = cairn::testing::RandomCraterField(12, 14, 40.0, 1.5, 4.0);
  PreparedWorld world{craters, geometry::GrowthOptions{0.6, 0.02}};
  Vec2 start{-2, -2}, goal{42, 42};
  PathResult Plan(const SamplingPlannerOptions& o) const {
    return PlanWithOmpl(world.graph().map(), start, goal, o);
  }
};

// Runs `beside` in one thread and reseeds OMPL's generator through other seedings in another,
// both until `main` has returned.
template <class Main>
auto WithOthersBeside(const std::function<void()>& beside, Main main) {
  std::atomic<bool> done{false};
  std::thread noise([&] {
    for (std::uint32_t k = 1; !done; ++k) {
      OmplSeeding::Make(k)->Construct([] { return 0; });
      std::this_thread::yield();
    }
  });
  std::thread other([&] {
    while (!done) beside();
  });
  auto result = main();
  done = true;
  noise.join();
  other.join();
  return result;
}

// The noise above does reach OMPL: an RNG created outside a Construct while it runs gets, at least
// once in 2 s of tries, a seed that OMPL's setSeed just before did not fix. (If this failed, the
// tests below could not fail.)
TEST(OmplSeeding, TheNoiseReseedsOmplsGenerator) {
  OmplSeeding::Make(1);  // quiets OMPL's console, as every plan does
  const auto draw = [] {
    ompl::RNG::setSeed(5);
    return ompl::RNG().uniformInt(0, 1 << 30);
  };
  const int fixed = draw();
  for (int i = 0; i < 200; ++i) ASSERT_EQ(draw(), fixed) << "setSeed fixes the next RNG";
  const bool reseeded = WithOthersBeside([] {},
                                         [&] {
                                           const auto until = std::chrono::steady_clock::now() +
                                                              std::chrono::seconds(2);
                                           while (std::chrono::steady_clock::now() < until)
                                             if (draw() != fixed) return true;
                                           return false;
                                         });
  EXPECT_TRUE(reseeded) << "the noise never reseeded OMPL between a setSeed and an RNG";
}

TEST(OmplSeeding, ASeedGivesThePathItGivesAlone) {
  const Field f;
  struct Case {
    std::string planner, state_space;
  };
  // Planners that stop at their first solution (FMT after its fixed sample count), in R² and in a
  // Dubins space. (PRM, PRM* and the RRT*s use their whole limit: their paths depend on time.)
  for (const Case& c :
       {Case{"RRTConnect", "R2"}, Case{"FMT", "R2"}, Case{"RRTConnect", "dubins"}}) {
    SCOPED_TRACE(c.planner + " in " + c.state_space);
    SamplingPlannerOptions o;
    o.planner = c.planner;
    o.state_space = c.state_space;
    o.turning_radius = 2;
    o.time_limit = 20;
    o.seed = 31;
    const PathResult alone = f.Plan(o);
    ASSERT_EQ(alone.status, QueryStatus::kOk) << alone.message;
    SamplingPlannerOptions other = o;
    other.seed = 32;
    other.planner = "RRTConnect";
    for (int round = 0; round < 20; ++round) {
      const PathResult beside = WithOthersBeside([&] { f.Plan(other); }, [&] { return f.Plan(o); });
      ASSERT_EQ(beside.status, QueryStatus::kOk) << beside.message;
      ASSERT_EQ(alone.path, beside.path) << "round " << round;
    }
  }
}

TEST(OmplSeeding, ASeedGivesTheArmPlanItGivesAlone) {
  geometry::SerialChain arm;
  for (double a : {0.5, 0.4, 0.3})
    arm.joints.push_back({geometry::JointType::kRevolute, 0, 0, a, 0});
  arm.capsules.assign(3, {0.05});
  ArmWorld world;
  world.AddSphere({{0.75, 0.75, 0}, 0.15});
  Eigen::VectorXd q_start = Eigen::Vector3d(0, 0, 0), q_goal = Eigen::Vector3d(M_PI / 2, 0, 0);
  ArmPlanOptions o;
  o.seed = 42;
  o.time_limit = 20;
  const ArmPlanResult alone = PlanArmMotion(arm, world, q_start, q_goal, o);
  ASSERT_EQ(alone.status, QueryStatus::kOk) << alone.message;
  const Field f;
  SamplingPlannerOptions other;
  other.planner = "RRTConnect";
  other.seed = 9;
  for (int round = 0; round < 20; ++round) {
    const ArmPlanResult beside = WithOthersBeside(
        [&] { f.Plan(other); }, [&] { return PlanArmMotion(arm, world, q_start, q_goal, o); });
    ASSERT_EQ(beside.status, QueryStatus::kOk) << beside.message;
    ASSERT_EQ(alone.waypoints, beside.waypoints) << "round " << round;
  }
}

// Two anytime plans that use their whole time limit, started together: both run to their limit
// and answer with a path (one plan at a time, the second timed out waiting for the first).
TEST(OmplSeeding, PlansDoNotWaitForEachOther) {
  const Field f;
  SamplingPlannerOptions o;
  o.planner = "RRTstar";
  o.time_limit = cairn::testing::kUnderSanitizers ? 3.0 : 1.0;
  o.seed = 4;
  PathResult first;
  std::thread t([&] { first = f.Plan(o); });
  SamplingPlannerOptions p = o;
  p.seed = 5;
  const PathResult second = f.Plan(p);
  t.join();
  EXPECT_EQ(first.status, QueryStatus::kOk) << first.message;
  EXPECT_EQ(second.status, QueryStatus::kOk) << second.message;
}

}  // namespace
}  // namespace cairn::planning
