#include "cairn/planning/arm_motion_planner.h"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "common/sanitizers.h"

#include <random>
#include <sstream>

namespace cairn::planning {
namespace {

using geometry::JointType;
using geometry::SerialChain;

// A planar three-link arm (links 0.5, 0.4, 0.3 m in the x-y plane), capsules of 5 cm.
SerialChain PlanarArm() {
  SerialChain c;
  for (double a : {0.5, 0.4, 0.3}) c.joints.push_back({JointType::kRevolute, 0, 0, a, 0});
  c.capsules.assign(3, {0.05});
  return c;
}

Eigen::VectorXd Q(std::initializer_list<double> v) {
  Eigen::VectorXd q(v.size());
  int i = 0;
  for (double x : v) q[i++] = x;
  return q;
}

// Closed-form clearance of the arm's capsules from spheres, written here independently of ArmWorld.
double SphereClearance(const SerialChain& c, const Eigen::VectorXd& q, const std::vector<SphereObstacle>& spheres) {
  const auto X = geometry::FramePoses(c, q);
  double best = INFINITY;
  for (int link = 1; link <= c.dof(); ++link) {
    const Eigen::Vector3d a = X[link - 1].translation(), b = X[link].translation();
    for (const auto& s : spheres) {
      const double t = std::clamp((s.center_0 - a).dot(b - a) / std::max(1e-30, (b - a).squaredNorm()), 0.0, 1.0);
      best = std::min(best, (a + t * (b - a) - s.center_0).norm() - c.capsules[link - 1].radius - s.radius);
    }
  }
  return best;
}

// The smallest clearance along the path, states at most 0.5 mm of arm motion apart (ten times
// denser than the planner's own re-check), by the independent formula.
double DenseClearance(const std::vector<Eigen::VectorXd>& path,
                      const std::function<double(const Eigen::VectorXd&)>& clearance) {
  double best = INFINITY;
  for (size_t i = 1; i < path.size(); ++i) {
    // Joint-space steps of at most 0.5 mm / 2.2 m: 2.2 m = 1.2 + 0.7 + 0.3, the reach beyond each
    // joint of the planar arm summed over its joints.
    const double reach = 2.2;
    const int k = std::max(2, static_cast<int>(std::ceil((path[i] - path[i - 1]).lpNorm<Eigen::Infinity>() * reach / 0.0005)));
    for (int s = 0; s <= k; ++s) best = std::min(best, clearance(path[i - 1] + (path[i] - path[i - 1]) * (double(s) / k)));
  }
  return best;
}

// SweepBound is what makes motions certified: on seeded random chains (revolute and prismatic
// joints) and segments, no frame origin or link-axis point moves farther than t * bound by t.
TEST(ArmMotionPlanner, SweepBoundCoversTheMotionOfEveryAxisPoint) {
  std::mt19937 rng(1207);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 200; ++trial) {
    SerialChain c;
    const int n = 1 + trial % 6;
    for (int j = 0; j < n; ++j)
      c.joints.push_back({(trial + j) % 4 == 3 ? JointType::kPrismatic : JointType::kRevolute, u(rng), u(rng) * 3, u(rng), u(rng) * 3});
    Eigen::VectorXd qa(n), qb(n);
    for (int j = 0; j < n; ++j) qa[j] = 2 * u(rng), qb[j] = 2 * u(rng);
    const double bound = SweepBound(c, qa, qb);
    const auto X0 = geometry::FramePoses(c, qa);
    for (int s = 1; s <= 50; ++s) {
      const double t = s / 50.0;
      const auto X = geometry::FramePoses(c, qa + t * (qb - qa));
      for (int i = 1; i <= n; ++i)
        for (double f : {0.0, 0.3, 0.7, 1.0}) {
          const Eigen::Vector3d p0 = (1 - f) * X0[i - 1].translation() + f * X0[i].translation();
          const Eigen::Vector3d p = (1 - f) * X[i - 1].translation() + f * X[i].translation();
          ASSERT_LE((p - p0).norm(), t * bound + 1e-12) << "trial " << trial << " link " << i << " t " << t;
        }
    }
  }
}

// Spheres the straight sweep would hit: every planner's path keeps the required clearance
// everywhere (checked 0.5 mm apart by the test's own formula), starts and ends at the request's
// joint vectors, and the reply's re-checked minimum agrees with the independent one.
TEST(ArmMotionPlanner, PathsKeepTheClearanceFromEverySphereEverywhere) {
  const SerialChain arm = PlanarArm();
  const std::vector<SphereObstacle> spheres = {{{0.75, 0.75, 0}, 0.15}, {{-0.2, 0.9, 0}, 0.1}, {{0.9, -0.4, 0}, 0.1}};
  ArmWorld world;
  for (const auto& s : spheres) world.AddSphere(s);
  const Eigen::VectorXd q_start = Q({0, 0, 0}), q_goal = Q({M_PI / 2, 0, 0});
  // The straight joint-space motion collides: the test is about avoiding something.
  ASSERT_LT(SphereClearance(arm, (q_start + q_goal) / 2, spheres), 0);
  // RRT* is left out under the sanitizers: 10-20x slower there, it found only approximate
  // solutions within 4 s (it does in Release within 1 s, bench-planners' arm problem).
  std::vector<std::string> planners = {"RRTConnect", "PRMstar"};
  if (!cairn::testing::kUnderSanitizers) planners.push_back("RRTstar");
  for (const std::string& planner : planners) {
    for (unsigned seed : {1u, 2u}) {
      ArmPlanOptions o;
      o.planner = planner;
      o.seed = seed;
      // RRTConnect stops at its first solution; the anytime planners use their whole limit, which
      // must leave room for a first solution on a loaded machine and under the sanitizers.
      o.time_limit = planner == "RRTConnect" ? 10.0 : cairn::testing::kUnderSanitizers ? 4.0 : 1.0;
      o.clearance = 0.02;
      ArmPlanResult r = PlanArmMotion(arm, world, q_start, q_goal, o);
      if (r.status != QueryStatus::kOk && planner != "RRTConnect") {
        // What is tested is clearance, not speed: with other tests beside it (ctest -j3) an anytime
        // planner may have only an approximate solution when its limit is up. One longer try.
        o.time_limit *= 10;
        r = PlanArmMotion(arm, world, q_start, q_goal, o);
      }
      ASSERT_EQ(r.status, QueryStatus::kOk) << planner << " seed " << seed << ": " << r.message;
      ASSERT_GE(r.waypoints.size(), 2u);
      EXPECT_EQ(r.waypoints.front(), q_start);
      EXPECT_EQ(r.waypoints.back(), q_goal);
      const double dense = DenseClearance(r.waypoints, [&](const Eigen::VectorXd& q) { return SphereClearance(arm, q, spheres); });
      EXPECT_GE(dense, o.clearance - 1e-9) << planner << " seed " << seed;
      EXPECT_GE(r.min_clearance, o.clearance - 1e-9);
      EXPECT_NEAR(r.min_clearance, dense, 0.01) << "the reply's re-check and the test's disagree";
      EXPECT_GT(r.checked_states, 10);
      double length = 0;
      for (size_t i = 1; i < r.waypoints.size(); ++i) length += (r.waypoints[i] - r.waypoints[i - 1]).norm();
      EXPECT_NEAR(r.length, length, 1e-9);
      EXPECT_GE(r.length, (q_goal - q_start).norm() - 1e-9);
    }
  }
}

TEST(ArmMotionPlanner, SameSeedSamePath) {
  ArmWorld world;
  world.AddSphere({{0.75, 0.75, 0}, 0.15});
  ArmPlanOptions o;
  o.seed = 42;
  const auto a = PlanArmMotion(PlanarArm(), world, Q({0, 0, 0}), Q({M_PI / 2, 0, 0}), o);
  const auto b = PlanArmMotion(PlanarArm(), world, Q({0, 0, 0}), Q({M_PI / 2, 0, 0}), o);
  ASSERT_EQ(a.status, QueryStatus::kOk) << a.message;
  ASSERT_EQ(a.waypoints.size(), b.waypoints.size());
  for (size_t i = 0; i < a.waypoints.size(); ++i) EXPECT_EQ(a.waypoints[i], b.waypoints[i]);
}

// Walls of OctoMap voxels: the arm must reach between them. Checked against the voxels' own
// boxes (points along every capsule axis, 2 mm apart, against every occupied leaf), not FCL.
TEST(ArmMotionPlanner, PathsKeepClearOfOctoMapVoxels) {
  octomap::OcTree tree(0.05);
  for (double z = -0.3; z <= 0.3; z += 0.05)
    for (double r = 0.75; r <= 1.4; r += 0.05) tree.updateNode(octomap::point3d(r * 0.7071, r * 0.7071, z), true);
  std::ostringstream bt;
  tree.writeBinary(bt);
  ArmWorld world;
  ASSERT_TRUE(world.AddOctreeBinary(bt.str()).ok());
  std::vector<std::pair<Eigen::Vector3d, double>> boxes;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it)
    if (tree.isNodeOccupied(*it)) boxes.push_back({{it.getX(), it.getY(), it.getZ()}, it.getSize()});
  ASSERT_GT(boxes.size(), 100u);
  const SerialChain arm = PlanarArm();
  const auto voxel_clearance = [&](const Eigen::VectorXd& q) {
    const auto X = geometry::FramePoses(arm, q);
    double best = INFINITY;
    for (int link = 1; link <= 3; ++link) {
      const Eigen::Vector3d a = X[link - 1].translation(), b = X[link].translation();
      const int k = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.002)));
      for (int s = 0; s <= k; ++s) {
        const Eigen::Vector3d p = a + (b - a) * (double(s) / k);
        for (const auto& [c, size] : boxes) {
          const Eigen::Vector3d d = ((p - c).cwiseAbs() - Eigen::Vector3d::Constant(size / 2)).cwiseMax(0.0);
          best = std::min(best, d.norm() - 0.05);
        }
      }
    }
    return best;
  };
  // From one side of the 45-degree wall to the other: the arm must fold to pass inside r = 0.75 (link 1 alone is 0.5 m).
  const Eigen::VectorXd q_start = Q({0.2, 0, 0}), q_goal = Q({1.3, 0, 0});
  ArmPlanOptions o;
  o.time_limit = 5;
  o.clearance = 0.01;
  o.check_step = 0.01;
  const ArmPlanResult r = PlanArmMotion(arm, world, q_start, q_goal, o);
  ASSERT_EQ(r.status, QueryStatus::kOk) << r.message;
  // The waypoints densely, by the test's own voxel distance (2 mm axis sampling: 1e-3 slack).
  double worst = INFINITY;
  for (size_t i = 1; i < r.waypoints.size(); ++i) {
    const Eigen::VectorXd& a = r.waypoints[i - 1];
    const Eigen::VectorXd& b = r.waypoints[i];
    const int k = std::max(2, static_cast<int>(std::ceil(SweepBound(arm, a, b) / 0.005)));
    for (int s = 0; s <= k; ++s) worst = std::min(worst, voxel_clearance(a + (b - a) * (double(s) / k)));
  }
  EXPECT_GE(worst, o.clearance - 1e-3);
  EXPECT_NEAR(r.min_clearance, worst, 0.01);
}

TEST(ArmMotionPlanner, BlockedEndsAndEnclosedGoalsGiveTheirStatuses) {
  const SerialChain arm = PlanarArm();
  ArmWorld world;
  world.AddSphere({{0, 1.1, 0}, 0.2});   // where q = (pi/2, 0, 0) puts the tool
  world.AddSphere({{0, -1.1, 0}, 0.2});  // and q = (-pi/2, 0, 0)
  ArmPlanOptions o;
  o.time_limit = 0.3;
  auto r = PlanArmMotion(arm, world, Q({0, 0, 0}), Q({M_PI / 2, 0, 0}), o);
  EXPECT_EQ(r.status, QueryStatus::kGoalInCollision) << r.message;
  EXPECT_NE(r.message.find("q_goal"), std::string::npos) << r.message;
  r = PlanArmMotion(arm, world, Q({-M_PI / 2, 0, 0}), Q({0, 0, 0}), o);
  EXPECT_EQ(r.status, QueryStatus::kStartInCollision) << r.message;
  // A one-link arm between two posts: from +x to -x it would have to pass through one of them.
  SerialChain one;
  one.joints.push_back({JointType::kRevolute, 0, 0, 1.0, 0});
  one.limits = {{-M_PI, M_PI}};
  ArmWorld posts;
  posts.AddSphere({{0, 0.6, 0}, 0.1});
  posts.AddSphere({{0, -0.6, 0}, 0.1});
  r = PlanArmMotion(one, posts, Q({0}), Q({3.0}), o);
  EXPECT_EQ(r.status, QueryStatus::kTimeout) << r.message;
  EXPECT_TRUE(r.waypoints.empty());
}

TEST(ArmMotionPlanner, RefusesBadRequestsNamingTheProblem) {
  const SerialChain arm = PlanarArm();
  const ArmWorld world;
  ArmPlanOptions o;
  o.planner = "RRTsharp";
  auto r = PlanArmMotion(arm, world, Q({0, 0, 0}), Q({1, 0, 0}), o);
  EXPECT_EQ(r.status, QueryStatus::kInvalidRequest);
  EXPECT_NE(r.message.find("RRTConnect"), std::string::npos) << r.message;
  o = {};
  r = PlanArmMotion(arm, world, Q({0, 0}), Q({1, 0, 0}), o);
  EXPECT_EQ(r.status, QueryStatus::kInvalidRequest);
  EXPECT_NE(r.message.find("q_start"), std::string::npos) << r.message;
  r = PlanArmMotion(arm, world, Q({0, 0, 0}), Q({1, NAN, 0}), o);
  EXPECT_EQ(r.status, QueryStatus::kInvalidRequest);
  SerialChain limited = arm;
  limited.limits.assign(3, {-1, 1});
  r = PlanArmMotion(limited, world, Q({0, 0, 0}), Q({1.5, 0, 0}), o);
  EXPECT_EQ(r.status, QueryStatus::kInvalidRequest);
  EXPECT_NE(r.message.find("q_goal[0] = 1.5"), std::string::npos) << r.message;
  o.clearance = -1;
  r = PlanArmMotion(arm, world, Q({0, 0, 0}), Q({1, 0, 0}), o);
  EXPECT_EQ(r.status, QueryStatus::kInvalidRequest);
  // No obstacles at all: the straight motion, clearance infinite.
  o = {};
  r = PlanArmMotion(arm, world, Q({0, 0, 0}), Q({1, 0, 0}), o);
  ASSERT_EQ(r.status, QueryStatus::kOk) << r.message;
  EXPECT_TRUE(std::isinf(r.min_clearance));
}

}  // namespace
}  // namespace cairn::planning
