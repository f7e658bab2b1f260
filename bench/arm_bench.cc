// Redundant-arm kernels against orocos-KDL on the same chains (issue targets on this 2-core
// machine): one 7-DOF null-space step with 10 obstacle points <= 10 us; a 200 x 200 two-joint
// singularity map <= 1 s; a full 1023-cell x 16-element skin sample processed well above the
// 1993 rate (7 Hz over 120 sensors).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <kdl/chainiksolvervel_pinv_nso.hpp>
#include <random>

#include "cairn/geometry/arm_presets.h"
#include "cairn/geometry/manipulability_map.h"
#include "cairn/planning/null_space_avoidance.h"
#include "common/kdl_chain.h"

namespace cairn {
namespace {

Eigen::VectorXd Q7() {
  Eigen::VectorXd q(7);
  q << 0.3, 0.7, -0.2, 1.1, 0.4, -0.6, 0.2;
  return q;
}

std::vector<planning::ObstaclePoint> TenPoints(const geometry::SerialChain& c, const Eigen::VectorXd& q) {
  const auto X = geometry::FramePoses(c, q);
  std::vector<planning::ObstaclePoint> pts;
  for (int k = 0; k < 10; ++k) {
    const int link = 2 + k % 6;
    planning::ObstaclePoint o;
    o.link = link;
    o.p_0 = 0.5 * (X[link - 1].translation() + X[link].translation()) + Eigen::Vector3d(0.01 * k, 0, 0);
    o.obstacle_0 = o.p_0 + Eigen::Vector3d(0.1, 0.05 * (k - 5), 0.1);
    o.distance = (o.p_0 - o.obstacle_0).norm();
    pts.push_back(o);
  }
  return pts;
}

void BM_Cairn_NullSpaceStep_7dof_10points(benchmark::State& state) {
  const auto c = geometry::RoboticsResearch1207();
  const auto q = Q7();
  const auto pts = TenPoints(c, q);
  const Eigen::Vector3d xe(0.05, -0.02, 0.03);
  for (auto _ : state) {
    auto s = planning::ComputeNullSpaceStep(c, q, xe, planning::TaskKind::kPosition, pts, {});
    benchmark::DoNotOptimize(s.qdot.data());
  }
}

// The 6-D tool twist every velocity-IK benchmark asks for (KDL's: TimeKdlVelocityIk's v).
Eigen::VectorXd TaskRate() {
  Eigen::VectorXd xe(6);
  xe << 0.1, -0.05, 0.02, 0.2, 0.1, -0.3;
  return xe;
}

// Mode 1 with a 6-D task: the same joint rates as KDL's ChainIkSolverVel_pinv (tests check it).
void BM_Cairn_Pinv_7dof(benchmark::State& state) {
  const auto c = geometry::RoboticsResearch1207();
  const auto q = Q7();
  const Eigen::VectorXd xe = TaskRate();
  for (auto _ : state) {
    auto s = planning::ComputeNullSpaceStep(c, q, xe, planning::TaskKind::kPose, {}, {});
    benchmark::DoNotOptimize(s.qdot.data());
  }
}

// KDL's velocity IK for the task rate the Cairn benchmarks use, at Q7().
template <typename Solver>
void TimeKdlVelocityIk(benchmark::State& state, Solver& solver) {
  const KDL::JntArray q = testing::ToKdl(Q7());
  KDL::JntArray qd(7);
  const KDL::Twist v(KDL::Vector(0.1, -0.05, 0.02), KDL::Vector(0.2, 0.1, -0.3));
  for (auto _ : state) {
    solver.CartToJnt(q, v, qd);
    benchmark::DoNotOptimize(qd.data.data());
  }
}

void BM_Kdl_Pinv_7dof(benchmark::State& state) {
  KDL::ChainIkSolverVel_pinv solver(testing::ToKdl(geometry::RoboticsResearch1207()), 1e-9, 150);
  TimeKdlVelocityIk(state, solver);
}

// Eq. 3 with KDL's joint-centring gradient as z: the same joint rates as ChainIkSolverVel_pinv_nso.
void BM_Cairn_PinvNso_7dof(benchmark::State& state) {
  const auto c = geometry::RoboticsResearch1207();
  const auto q = Q7();
  const Eigen::VectorXd xe = TaskRate();
  for (auto _ : state) {
    const Eigen::VectorXd z = -0.5 * 0.5 * q.squaredNorm() * q / q.squaredNorm();
    Eigen::VectorXd qd = planning::RedundancyResolution(geometry::Jacobian(c, q, 7, 0), xe, z);
    benchmark::DoNotOptimize(qd.data());
  }
}

void BM_Kdl_PinvNso_7dof(benchmark::State& state) {
  const auto kc = testing::ToKdl(geometry::RoboticsResearch1207());
  KDL::ChainIkSolverVel_pinv_nso solver(kc, testing::ToKdl(Eigen::VectorXd::Zero(7)),
                                        testing::ToKdl(Eigen::VectorXd::Ones(7)), 1e-9, 150, 0.5);
  TimeKdlVelocityIk(state, solver);
}

void BM_SingularityMap_200x200_RR1207_joints2_4(benchmark::State& state) {
  const auto c = geometry::RoboticsResearch1207();
  geometry::JointGridSpec spec;
  spec.joint_i = 1;
  spec.joint_j = 3;
  spec.cells_i = spec.cells_j = 200;
  const auto J = geometry::ChainTaskJacobian(c, {0, 1, 2});
  for (auto _ : state) {
    auto m = geometry::ComputeJointGridMap(J, Q7(), spec);
    benchmark::DoNotOptimize(m.value.data());
  }
}

void BM_SingularityMap_200x200_LaserTracker(benchmark::State& state) {
  geometry::JointGridSpec spec;
  spec.joint_i = 1;
  spec.joint_j = 2;
  spec.lo_i = -M_PI / 2, spec.hi_i = M_PI / 2, spec.lo_j = -M_PI / 4, spec.hi_j = M_PI / 4;
  const Eigen::Vector3d bi = Eigen::Vector3d(1, 0, 1).normalized();
  for (auto _ : state) {
    auto m = geometry::ComputeJointGridMap(
        [&](const Eigen::VectorXd& q) { return Eigen::MatrixXd(geometry::LaserTrackerJacobian(q, bi)); },
        Eigen::Vector3d(1, 0, 0), spec);
    benchmark::DoNotOptimize(m.value.data());
  }
}

// One full skin sample: 1023 cells x 16 elements = 16368 readings (5% seeing something) ->
// obstacle points -> the 10 closest into one null-space step.
void BM_SkinSample_1023x16(benchmark::State& state) {
  const auto c = geometry::RoboticsResearch1207();
  const auto q = Q7();
  std::mt19937 rng(1993);
  std::uniform_real_distribution<double> u(-0.05, 0.05), r(0.02, 0.6);
  std::vector<planning::SkinReading> readings;
  for (int i = 0; i < 1023 * 16; ++i) {
    planning::SkinReading s;
    s.link = 1 + i % 7;
    s.p_L = Eigen::Vector3d(u(rng), u(rng), u(rng));
    s.n_L = Eigen::Vector3d(u(rng), u(rng), 0.05).normalized();
    s.range = i % 20 == 0 ? r(rng) * 0.5 : 0.35;  // ~5% in range
    readings.push_back(s);
  }
  const Eigen::Vector3d xe(0.05, -0.02, 0.03);
  for (auto _ : state) {
    const auto X = geometry::FramePoses(c, q);
    auto pts = planning::ObstaclePointsFromSkin(c, X, readings, 0.35);
    if (pts.size() > 10) {
      std::nth_element(pts.begin(), pts.begin() + 10, pts.end(),
                       [](const auto& a, const auto& b) { return a.distance < b.distance; });
      pts.resize(10);
    }
    auto s = planning::ComputeNullSpaceStep(c, q, xe, planning::TaskKind::kPosition, pts, {});
    benchmark::DoNotOptimize(s.qdot.data());
  }
  state.counters["elements"] = 1023 * 16;
}

BENCHMARK(BM_Cairn_NullSpaceStep_7dof_10points);
BENCHMARK(BM_Cairn_Pinv_7dof);
BENCHMARK(BM_Kdl_Pinv_7dof);
BENCHMARK(BM_Cairn_PinvNso_7dof);
BENCHMARK(BM_Kdl_PinvNso_7dof);
BENCHMARK(BM_SingularityMap_200x200_RR1207_joints2_4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SingularityMap_200x200_LaserTracker)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SkinSample_1023x16)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace cairn

BENCHMARK_MAIN();
